precision highp float;
uniform vec3 u_LightPosition, u_LightColor, u_AmbientLight, u_SpecularLight, u_EyePosition, u_Attenuation;
uniform float u_Shininess;
varying vec3 v_Normal, v_Position;
varying vec4 v_Color;
float falloff(float d) { return 1.0 / dot(u_Attenuation, vec3(1.0, d, d * d)); }
void main() {
  vec3 n = normalize(v_Normal);
  vec3 l = normalize(u_LightPosition - v_Position);
  vec3 v = normalize(v_Position - u_EyePosition);
  float lambert = dot(n, l);
  vec3 result = u_AmbientLight * v_Color.rgb;
  if (lambert > 0.0) {
    float s = pow(max(dot(reflect(-l, n), v), 0.0), u_Shininess);
    result += falloff(distance(u_LightPosition, v_Position)) * (lambert * u_LightColor * v_Color.rgb + s * u_SpecularLight);
  }
  gl_FragColor = vec4(result, v_Color.a);
}
