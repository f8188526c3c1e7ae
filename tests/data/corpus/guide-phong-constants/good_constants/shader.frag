precision highp float;
uniform vec3 u_LightColor;
uniform vec3 u_LightPosition;
uniform vec3 u_AmbientLight;
uniform vec3 u_EyePosition;
varying vec3 v_Normal;
varying vec3 v_Position;
varying vec4 v_Color;
const float ks = 0.5;
const float shininess = 32.0;
const vec3 specularLight = vec3(1.0, 1.0, 1.0);
void main() {
  vec3 N = normalize(v_Normal);
  vec3 L = normalize(u_LightPosition - v_Position);
  vec3 V = normalize(u_EyePosition - v_Position);
  float nDotL = max(dot(N, L), 0.0);
  vec3 spec = vec3(0.0);
  if (nDotL > 0.0) spec = ks * specularLight * pow(max(dot(reflect(-L, N), V), 0.0), shininess);
  gl_FragColor = vec4(u_AmbientLight * v_Color.rgb + u_LightColor * v_Color.rgb * nDotL + spec, v_Color.a);
}
