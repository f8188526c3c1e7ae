// Point light per vertex, world space
attribute vec4 a_Position, a_Normal, a_Color;
uniform mat4 u_MvpMatrix, u_ModelMatrix, u_NormalMatrix;
uniform vec3 u_LightPosition, u_LightColor, u_AmbientLight;
varying lowp vec4 v_Color;
vec3 lambert(vec3 p, vec3 n, vec3 base) {
  vec3 l = normalize(u_LightPosition - p);
  return base * (u_AmbientLight + u_LightColor * max(0.0, dot(n, l)));
}
void main() {
  vec3 p = (u_ModelMatrix * a_Position).xyz;
  vec3 n = normalize((u_NormalMatrix * vec4(a_Normal.xyz, 0.0)).xyz);
  v_Color = vec4(lambert(p, n, a_Color.rgb), 1.0);
  gl_Position = u_MvpMatrix * a_Position;
}
