// Mutant of LightedCube.js: the light direction is used as if it pointed from the light to the
// surface, so lit faces go dark and the faces turned away get the light.
attribute vec4 a_Position;
attribute vec4 a_Color;
attribute vec4 a_Normal;
uniform mat4 u_MvpMatrix;
uniform vec3 u_LightColor;
uniform vec3 u_LightDirection;
varying vec4 v_Color;
void main() {
  gl_Position = u_MvpMatrix * a_Position;
  vec3 normal = normalize(a_Normal.xyz);
  float nDotL = max(dot(-u_LightDirection, normal), 0.0);  // MISTAKE: l negated
  vec3 diffuse = u_LightColor * a_Color.rgb * nDotL;
  v_Color = vec4(diffuse, a_Color.a);
}
