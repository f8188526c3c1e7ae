#version 300 es
// shadedSphere, per fragment: after Angel & Shreiner, chapter 6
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
  vec3 pos = aPosition.xyz;
  if (uLightPosition.w == 0.0) L = uLightPosition.xyz;
  else L = uLightPosition.xyz - pos;
  E = -pos;
  N = uNormalMatrix * aNormal.xyz;
  gl_Position = uProjectionMatrix * uModelViewMatrix * aPosition;
}
