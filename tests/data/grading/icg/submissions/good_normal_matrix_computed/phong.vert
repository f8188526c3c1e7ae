#version 300 es
// Per-fragment Phong in eye space, after Angel & Shreiner, Interactive Computer Graphics 8e.
in vec4 aPosition;
in vec4 aNormal;
uniform mat4 uModelViewMatrix;
uniform mat4 uProjectionMatrix;
uniform vec4 uLightPosition;
out vec3 N;
out vec3 L;
out vec3 E;
void main() {
  vec3 pos = (uModelViewMatrix * aPosition).xyz;
  if (uLightPosition.w == 0.0) L = uLightPosition.xyz;
  else L = uLightPosition.xyz - pos;
  E = -pos;
  N = transpose(inverse(mat3(uModelViewMatrix))) * aNormal.xyz;  // computed, not passed in
  gl_Position = uProjectionMatrix * uModelViewMatrix * aPosition;
}
