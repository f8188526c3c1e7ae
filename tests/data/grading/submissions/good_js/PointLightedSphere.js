// PointLightedSphere.js (after the WebGL Programming Guide, chapter 8)
// Vertex shader program
var VSHADER_SOURCE =
  '// Per-fragment Phong lighting of a point light with a distance term (webgl-guide profile with\n' +
  '// the course\'s specular extensions), after PointLightedCube_perFragment.js.\n' +
  'attribute vec4 a_Position;\n' +  // a comment between the pieces
  'attribute vec4 a_Color;\n' +
  'attribute vec4 a_Normal;\n' +
  'uniform mat4 u_MvpMatrix;\n' +
  'uniform mat4 u_ModelMatrix;\n' +
  'uniform mat4 u_NormalMatrix;\n' +
  'varying vec3 v_Position;\n' +
  'varying vec3 v_Normal;\n' +
  'varying vec4 v_Color;\n' +
  'void main() {\n' +
  '  gl_Position = u_MvpMatrix * a_Position;\n' +
  '  v_Position = vec3(u_ModelMatrix * a_Position);\n' +
  '  v_Normal = normalize(vec3(u_NormalMatrix * vec4(a_Normal.xyz, 0.0)));\n' +
  '  v_Color = a_Color;\n' +
  '}\n';

// Fragment shader program
var FSHADER_SOURCE =
  '#ifdef GL_ES\n' +
  'precision highp float;\n' +
  '#endif\n' +  // a comment between the pieces
  'uniform vec3 u_LightColor;\n' +
  'uniform vec3 u_LightPosition;\n' +
  'uniform vec3 u_AmbientLight;\n' +
  'uniform vec3 u_SpecularLight;\n' +
  'uniform float u_Shininess;\n' +
  'uniform vec3 u_EyePosition;\n' +
  'uniform vec3 u_Attenuation;\n' +
  'varying vec3 v_Position;\n' +
  'varying vec3 v_Normal;\n' +
  'varying vec4 v_Color;\n' +
  'void main() {\n' +
  '  vec3 normal = normalize(v_Normal);\n' +
  '  vec3 toLight = u_LightPosition - v_Position;\n' +
  '  float d = length(toLight);\n' +
  '  vec3 l = toLight / d;\n' +
  '  vec3 v = normalize(u_EyePosition - v_Position);\n' +
  '  float f = 1.0 / (u_Attenuation.x + u_Attenuation.y * d + u_Attenuation.z * d * d);\n' +
  '  float nDotL = dot(l, normal);\n' +
  '  vec3 diffuse = u_LightColor * v_Color.rgb * max(nDotL, 0.0);\n' +
  '  vec3 specular = vec3(0.0);\n' +
  '  if (nDotL > 0.0) {\n' +
  '    vec3 r = reflect(-l, normal);\n' +
  '    specular = u_SpecularLight * pow(max(dot(r, v), 0.0), u_Shininess);\n' +
  '  }\n' +
  '  vec3 ambient = u_AmbientLight * v_Color.rgb;\n' +
  '  gl_FragColor = vec4(ambient + f * (diffuse + specular), v_Color.a);\n' +
  '}\n';

function main() {
  var canvas = document.getElementById('webgl');
  var gl = getWebGLContext(canvas);
  if (!initShaders(gl, VSHADER_SOURCE, FSHADER_SOURCE)) return;
}
