#version 300 es
precision highp float;
in vec3 N;
in vec3 L;
in vec3 E;
uniform vec4 uAmbientProduct;
uniform vec4 uDiffuseProduct;
uniform vec4 uSpecularProduct;
uniform float uShininess;
out vec4 fColor;
void main() {
  vec3 n = normalize(N);
  vec3 l = normalize(L);
  vec3 e = normalize(E);
  vec3 h = normalize(l + e);
  float Kd = max(dot(l, n), 0.0);
  vec4 diffuse = Kd * uDiffuseProduct;
  float Ks = pow(max(dot(n, h), 0.0), uShininess);
  vec4 specular = Ks * uSpecularProduct;
  if (dot(l, n) < 0.0) specular = vec4(0.0, 0.0, 0.0, 1.0);
  fColor = uAmbientProduct + diffuse + specular;
  fColor.a = 1.0;
}
