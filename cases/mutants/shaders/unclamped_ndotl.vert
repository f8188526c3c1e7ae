// Mutant of LightedCube_ambient.js: n.l is not clamped at 0, so faces turned away from the
// light get a negative diffuse term that eats into the ambient light.
attribute vec4 a_Position;
attribute vec4 a_Color;
attribute vec4 a_Normal;
uniform mat4 u_MvpMatrix;
uniform vec3 u_LightColor;
uniform vec3 u_LightDirection;
uniform vec3 u_AmbientLight;
varying vec4 v_Color;
void main() {
  gl_Position = u_MvpMatrix * a_Position;
  vec3 normal = normalize(a_Normal.xyz);
  float nDotL = dot(u_LightDirection, normal);  // MISTAKE: max(..., 0.0) left out
  vec3 diffuse = u_LightColor * a_Color.rgb * nDotL;
  vec3 ambient = u_AmbientLight * a_Color.rgb;
  v_Color = vec4(diffuse + ambient, a_Color.a);
}
