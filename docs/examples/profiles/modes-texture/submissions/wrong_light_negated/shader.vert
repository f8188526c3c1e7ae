attribute vec4 a_Position;
attribute vec4 a_Normal;
attribute vec2 a_TexCoord;
uniform mat4 u_MvpMatrix;
uniform mat4 u_NormalMatrix;
uniform vec3 u_LightColor;
uniform vec3 u_LightDirection;
uniform vec3 u_AmbientLight;
uniform int u_Mode;
varying vec3 v_Light;
varying vec2 v_TexCoord;
void main() {
  gl_Position = u_MvpMatrix * a_Position;
  vec3 normal = normalize(vec3(u_NormalMatrix * a_Normal));
  float nDotL = max(dot(-u_LightDirection, normal), 0.0);
  if (u_Mode == 0) v_Light = vec3(1.0);
  else if (u_Mode == 1) v_Light = u_LightColor * nDotL;
  else v_Light = u_LightColor * nDotL + u_AmbientLight;
  v_TexCoord = a_TexCoord;
}
