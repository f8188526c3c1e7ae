// Mutant of LightedCube.js: n.l remapped to [0, 1] ("half Lambert"), a common stylised
// variant that is not the model the case asks for.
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
  float nDotL = dot(u_LightDirection, normal) * 0.5 + 0.5;  // MISTAKE: not Lambert's law
  vec3 diffuse = u_LightColor * a_Color.rgb * nDotL;
  v_Color = vec4(diffuse, a_Color.a);
}
