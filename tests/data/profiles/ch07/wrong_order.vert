// LightedCube with chapter 7's matrices apart: the shader builds its MVP itself
attribute vec4 a_Position;
attribute vec4 a_Color;
attribute vec4 a_Normal;
uniform mat4 u_ModelMatrix;
uniform mat4 u_ViewMatrix;
uniform mat4 u_ProjMatrix;
uniform mat4 u_NormalMatrix;
uniform vec3 u_LightColor;
uniform vec3 u_LightDirection;
uniform vec3 u_AmbientLight;
varying vec4 v_Color;
void main() {
  gl_Position = u_ProjMatrix * u_ModelMatrix * u_ViewMatrix * a_Position;  // the order swapped
  vec3 normal = normalize(vec3(u_NormalMatrix * a_Normal));
  float nDotL = max(dot(u_LightDirection, normal), 0.0);
  v_Color = vec4(u_LightColor * a_Color.rgb * nDotL + u_AmbientLight * a_Color.rgb, a_Color.a);
}
