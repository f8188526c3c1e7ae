#version 300 es
precision highp float;
in vec3 N;
in vec3 L;
in vec3 E;
uniform vec4 uAmbientProduct;
uniform vec4 uDiffuseProduct;
uniform vec4 uSpecularProduct;
uniform float uShininess;
uniform vec4 uLightPosition;
uniform vec3 uAttenuation;
out vec4 fColor;
void main() {
  vec3 n = normalize(N);
  vec3 l = normalize(L);
  vec3 e = normalize(E);
  float f = 1.0;
  if (uLightPosition.w != 0.0) {
    float d = length(L);
    f = 1.0 / (uAttenuation.x + uAttenuation.y * d + uAttenuation.z * d * d);
  }
  float Kd = max(dot(l, n), 0.0);
  vec4 diffuse = Kd * uDiffuseProduct;
  vec4 specular = vec4(0.0);
  if (dot(l, n) > 0.0) {
    vec3 r = reflect(-l, n);
    specular = pow(max(dot(r, e), 0.0), uShininess) * uSpecularProduct;
  }
  fColor = uAmbientProduct + f * (diffuse + specular);
  fColor.a = 1.0;
}
