#ifdef GL_ES
precision highp float;
#endif
uniform vec3 u_LightColor;
uniform vec3 u_LightPosition;
uniform vec3 u_AmbientLight;
uniform vec3 u_SpecularLight;
uniform float u_Shininess;
uniform vec3 u_EyePosition;
uniform vec3 u_Attenuation;
varying vec3 v_Normal;
varying vec3 v_Position;
varying vec4 v_Color;
void main() {
  vec3 N = normalize(v_Normal);
  vec3 toLight = u_LightPosition - v_Position;
  float d = length(toLight);
  vec3 L = toLight / d;
  vec3 V = normalize(u_EyePosition - v_Position);
  float nDotL = max(dot(N, L), 0.0);
  float att = 1.0 / (u_Attenuation.x + u_Attenuation.y * d + u_Attenuation.z * d * d);
  vec3 spec = vec3(0.0);
  if (nDotL > 0.0) {
    vec3 R = reflect(-L, N);
    spec = u_SpecularLight * pow(max(dot(R, V), 0.0), u_Shininess);
  }
  vec3 color = u_AmbientLight * v_Color.rgb + att * (u_LightColor * v_Color.rgb * nDotL + spec);
  gl_FragColor = vec4(color, v_Color.a);
}
