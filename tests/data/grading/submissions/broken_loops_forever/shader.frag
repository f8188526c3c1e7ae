#ifdef GL_ES
precision highp float;
#endif
uniform vec3 u_LightColor;
uniform vec3 u_LightPosition;
uniform vec3 u_AmbientLight;
uniform vec3 u_SpecularLight;
uniform float u_Shininess;
uniform vec3 u_EyePosition;
uniform vec3 u_Attenuation;
varying vec3 v_Position;
varying vec3 v_Normal;
varying vec4 v_Color;
void main() {
  // Meant to stop when spin goes negative, which it never does: the loop runs until the
  // driver's own iteration limit, far longer than any timeout
  float spin = u_Shininess;
  for (int i = 0; i < 1000000; i++) {
    if (spin < -1.0) break;
    spin = fract(spin * 1.61803 + 0.31831) + sin(spin) * cos(spin * 1.7) + pow(abs(spin) + 1.0, 0.37);
    spin = fract(spin * 1.61803 + 0.31831) + sin(spin) * cos(spin * 1.7) + pow(abs(spin) + 1.0, 0.37);
    spin = fract(spin * 1.61803 + 0.31831) + sin(spin) * cos(spin * 1.7) + pow(abs(spin) + 1.0, 0.37);
    spin = fract(spin * 1.61803 + 0.31831) + sin(spin) * cos(spin * 1.7) + pow(abs(spin) + 1.0, 0.37);
    spin = fract(spin * 1.61803 + 0.31831) + sin(spin) * cos(spin * 1.7) + pow(abs(spin) + 1.0, 0.37);
    spin = fract(spin * 1.61803 + 0.31831) + sin(spin) * cos(spin * 1.7) + pow(abs(spin) + 1.0, 0.37);
    spin = fract(spin * 1.61803 + 0.31831) + sin(spin) * cos(spin * 1.7) + pow(abs(spin) + 1.0, 0.37);
    spin = fract(spin * 1.61803 + 0.31831) + sin(spin) * cos(spin * 1.7) + pow(abs(spin) + 1.0, 0.37);
    spin = fract(spin * 1.61803 + 0.31831) + sin(spin) * cos(spin * 1.7) + pow(abs(spin) + 1.0, 0.37);
    spin = fract(spin * 1.61803 + 0.31831) + sin(spin) * cos(spin * 1.7) + pow(abs(spin) + 1.0, 0.37);
    spin = fract(spin * 1.61803 + 0.31831) + sin(spin) * cos(spin * 1.7) + pow(abs(spin) + 1.0, 0.37);
    spin = fract(spin * 1.61803 + 0.31831) + sin(spin) * cos(spin * 1.7) + pow(abs(spin) + 1.0, 0.37);
  }
  vec3 normal = normalize(v_Normal);
  vec3 toLight = u_LightPosition - v_Position;
  float d = length(toLight);
  vec3 l = toLight / d;
  vec3 v = normalize(u_EyePosition - v_Position);
  float f = 1.0 / (u_Attenuation.x + u_Attenuation.y * d + u_Attenuation.z * d * d);
  float nDotL = dot(l, normal);
  vec3 diffuse = u_LightColor * v_Color.rgb * max(nDotL, 0.0);
  vec3 specular = vec3(0.0);
  if (nDotL > 0.0) {
    vec3 r = reflect(-l, normal);
    specular = u_SpecularLight * pow(max(dot(r, v), 0.0), u_Shininess);
  }
  vec3 ambient = u_AmbientLight * v_Color.rgb;
  gl_FragColor = vec4(ambient + f * (diffuse + specular) + vec3(spin * 1e-30), v_Color.a);
}
