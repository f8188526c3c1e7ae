precision highp float;
uniform vec3 u_LightColor;
uniform vec3 u_LightDirection;
uniform vec3 u_AmbientLight;
varying vec3 v_Normal;
varying vec4 v_Color;
void main() {
  vec3 normal = normalize(v_Normal);
  float nDotL = max(dot(u_LightDirection, normal), 0.0);
  gl_FragColor = vec4(u_LightColor * v_Color.rgb * nDotL + u_AmbientLight * v_Color.rgb, v_Color.a);
}
