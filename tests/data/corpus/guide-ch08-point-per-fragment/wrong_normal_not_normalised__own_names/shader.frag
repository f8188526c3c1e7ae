precision highp float;
uniform vec3 u_LightPosition;
uniform vec3 u_LightColor;
uniform vec3 u_AmbientLight;
varying vec3 fragPos;
varying vec3 fragNormal;
varying vec3 fragColor;
void main() {
  vec3 N = fragNormal;
  vec3 L = normalize(u_LightPosition - fragPos);
  float lambert = max(dot(N, L), 0.0);
  vec3 rgb = fragColor * u_AmbientLight + fragColor * u_LightColor * lambert;
  gl_FragColor = vec4(rgb, 1.0);
}
