#version 300 es
precision mediump float;
in vec3 N;
in vec3 L;
in vec3 E;
uniform vec4 ambientProduct, diffuseProduct, specularProduct;
uniform float shininess;
out vec4 fragColor;
void main() {
  vec3 n = normalize(N), l = normalize(L), e = normalize(E);
  float d = dot(l, n);
  vec3 c = ambientProduct.rgb;
  if (d > 0.0) {
    c += d * diffuseProduct.rgb;
    c += pow(max(dot(n, normalize(l + e)), 0.0), shininess) * specularProduct.rgb;
  }
  fragColor = vec4(c, 1.0);
}
