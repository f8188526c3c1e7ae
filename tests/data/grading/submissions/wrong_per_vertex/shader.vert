// Gouraud shading: the right model, at the wrong frequency
attribute vec4 a_Position;
attribute vec4 a_Color;
attribute vec4 a_Normal;
uniform mat4 u_MvpMatrix;
uniform mat4 u_ModelMatrix;
uniform mat4 u_NormalMatrix;
uniform vec3 u_LightColor;
uniform vec3 u_LightPosition;
uniform vec3 u_AmbientLight;
uniform vec3 u_SpecularLight;
uniform float u_Shininess;
uniform vec3 u_EyePosition;
uniform vec3 u_Attenuation;
varying vec4 v_Color;
void main() {
  gl_Position = u_MvpMatrix * a_Position;
  vec3 p = vec3(u_ModelMatrix * a_Position);
  vec3 normal = normalize(vec3(u_NormalMatrix * vec4(a_Normal.xyz, 0.0)));
  vec3 toLight = u_LightPosition - p;
  float d = length(toLight);
  vec3 l = toLight / d;
  vec3 v = normalize(u_EyePosition - p);
  float f = 1.0 / (u_Attenuation.x + u_Attenuation.y * d + u_Attenuation.z * d * d);
  float nDotL = dot(l, normal);
  vec3 diffuse = u_LightColor * a_Color.rgb * max(nDotL, 0.0);
  vec3 specular = vec3(0.0);
  if (nDotL > 0.0) specular = u_SpecularLight * pow(max(dot(reflect(-l, normal), v), 0.0), u_Shininess);
  v_Color = vec4(u_AmbientLight * a_Color.rgb + f * (diffuse + specular), a_Color.a);
}
