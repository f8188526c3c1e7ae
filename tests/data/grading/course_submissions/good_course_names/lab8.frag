#ifdef GL_ES
precision highp float;
#endif
uniform vec3 uLightCol;
uniform vec3 uLightPos;
uniform vec3 uAmbient;
uniform vec3 uSpecular;
uniform float uShine;
uniform vec3 uEye;
uniform vec3 uAtten;
varying vec3 v_Position;
varying vec3 v_Normal;
varying vec4 v_Color;
void main() {
  vec3 normal = normalize(v_Normal);
  vec3 toLight = uLightPos - v_Position;
  float d = length(toLight);
  vec3 l = toLight / d;
  vec3 v = normalize(uEye - v_Position);
  float f = 1.0 / (uAtten.x + uAtten.y * d + uAtten.z * d * d);
  float nDotL = dot(l, normal);
  vec3 diffuse = uLightCol * v_Color.rgb * max(nDotL, 0.0);
  vec3 specular = vec3(0.0);
  if (nDotL > 0.0) {
    vec3 r = reflect(-l, normal);
    specular = uSpecular * pow(max(dot(r, v), 0.0), uShine);
  }
  vec3 ambient = uAmbient * v_Color.rgb;
  gl_FragColor = vec4(ambient + f * (diffuse + specular), v_Color.a);
}
