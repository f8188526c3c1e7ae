// Per-fragment Phong lighting of a point light with a distance term (webgl-guide profile with
// the course's specular extensions), after PointLightedCube_perFragment.js.
attribute vec4 aPos;
attribute vec4 aCol;
attribute vec4 aNorm;
uniform mat4 uMVP;
uniform mat4 uModel;
uniform mat4 uNormalMat;
varying vec3 v_Position;
varying vec3 v_Normal;
varying vec4 v_Color;
void main() {
  gl_Position = uMVP * aPos;
  v_Position = vec3(uModel * aPos);
  v_Normal = normalize(vec3(uNormalMat * vec4(aNorm.xyz, 0.0)));
  v_Color = aCol;
}
