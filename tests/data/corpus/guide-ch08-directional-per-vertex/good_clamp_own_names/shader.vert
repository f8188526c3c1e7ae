// Lab 3, directional light (Gouraud)
attribute vec4 a_Position;
attribute vec4 a_Normal;
attribute vec4 a_Color;
uniform mat4 u_MvpMatrix;
uniform mat4 u_NormalMatrix;
uniform vec3 u_LightDirection;   // normalised by the JavaScript
uniform vec3 u_DiffuseLight;
uniform vec3 u_AmbientLight;
varying vec3 v_Shade;
void main() {
  vec4 n4 = u_NormalMatrix * vec4(a_Normal.xyz, 0.0);
  vec3 n = normalize(n4.xyz);
  vec3 shade = u_AmbientLight * a_Color.rgb;
  shade += u_DiffuseLight * a_Color.rgb * clamp(dot(n, u_LightDirection), 0.0, 1.0);
  v_Shade = shade;
  gl_Position = u_MvpMatrix * a_Position;
}
