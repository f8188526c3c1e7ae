#version 300 es
in vec4 aPosition;
in vec4 aNormal;
uniform mat4 uModelViewMatrix;
uniform mat4 uProjectionMatrix;
uniform mat3 uNormalMatrix;
uniform vec4 uLightPosition;
uniform vec4 uAmbientProduct;
uniform vec4 uDiffuseProduct;
uniform vec4 uSpecularProduct;
uniform float uShininess;
out vec4 vColor;
void main() {
  vec3 pos = (uModelViewMatrix * aPosition).xyz;
  vec3 L;
  if (uLightPosition.w == 0.0) L = normalize(uLightPosition.xyz);
  else L = normalize(uLightPosition.xyz - pos);
  vec3 E = normalize(-pos);
  vec3 H = normalize(L + E);
  vec3 N = normalize((uModelViewMatrix * vec4(aNormal.xyz, 0.0)).xyz);
  float Kd = max(dot(L, N), 0.0);
  vec4 diffuse = Kd * uDiffuseProduct;
  float Ks = pow(max(dot(N, H), 0.0), uShininess);
  vec4 specular = Ks * uSpecularProduct;
  if (dot(L, N) < 0.0) specular = vec4(0.0, 0.0, 0.0, 1.0);
  vColor = uAmbientProduct + diffuse + specular;
  vColor.a = 1.0;
  gl_Position = uProjectionMatrix * uModelViewMatrix * aPosition;
}
