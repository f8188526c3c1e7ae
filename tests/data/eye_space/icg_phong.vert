#version 300 es
// Per-fragment Phong in eye space with a distance term, in Angel & Shreiner's conventions
// (Interactive Computer Graphics, chapter 6): the light and eye vectors are formed per vertex in
// eye space and interpolated. A correct shader: it must pass every case it can express.
in vec4 aPosition;
in vec4 aNormal;
uniform mat4 uModelViewMatrix;
uniform mat4 uProjectionMatrix;
uniform mat3 uNormalMatrix;
uniform vec4 uLightPosition;
out vec3 N;
out vec3 L;
out vec3 E;
void main() {
  vec3 pos = (uModelViewMatrix * aPosition).xyz;
  L = uLightPosition.w == 0.0 ? uLightPosition.xyz : uLightPosition.xyz - pos;
  E = -pos;
  N = uNormalMatrix * aNormal.xyz;
  gl_Position = uProjectionMatrix * uModelViewMatrix * aPosition;
}
