attribute vec4 a_Position;
attribute vec4 a_Normal;
attribute vec4 a_Color;
uniform mat4 u_MvpMatrix;
uniform mat4 u_ModelMatrix;
uniform mat4 u_NormalMatrix;
varying vec3 fragPos;
varying vec3 fragNormal;
varying vec3 fragColor;
void main() {
  vec4 world = u_ModelMatrix * a_Position;
  fragPos = world.xyz;
  fragNormal = mat3(u_NormalMatrix) * a_Normal.xyz;
  fragColor = a_Color.rgb;
  gl_Position = u_MvpMatrix * a_Position;
}
