#!/usr/bin/env python3
"""Writes the grading corpus (tests/data/corpus/<assignment>/<submission>/): shaders written here in
the two textbook conventions, each correct or with one typical mistake, for the ready assignments
of assignments/. A folder's name says what it is: good_<style>, or wrong_<mistake>[__<variant>]
with <mistake> a name of the catalogue (shadecheck cases --sensitivity lists them). Run it from
anywhere; it rewrites the corpus. The files it writes are committed: the tests read them, not this.
"""
import os
import shutil

HERE = os.path.dirname(os.path.abspath(__file__))


def edit(text, pairs):
    for old, new in pairs:
        assert old in text, (old, text)
        text = text.replace(old, new, 1)
    return text


def js_strings(src):
    # the Guide's concatenated one-line strings
    out = []
    for line in src.rstrip("\n").split("\n"):
        out.append("  '" + line.replace("\\", "\\\\").replace("'", "\\'") + "\\n' +")
    out[-1] = out[-1][:-2] + ";"
    return "\n".join(out)


def write(assignment, name, vert, frag, form="files"):
    d = os.path.join(HERE, assignment, name)
    os.makedirs(d, exist_ok=True)
    if form == "files":
        with open(os.path.join(d, "shader.vert"), "w") as f:
            f.write(vert)
        with open(os.path.join(d, "shader.frag"), "w") as f:
            f.write(frag)
    elif form == "js":
        with open(os.path.join(d, "main.js"), "w") as f:
            f.write("// " + name + ": after the WebGL Programming Guide, chapter 8\n")
            f.write("var VSHADER_SOURCE =\n" + js_strings(vert) + "\n\n")
            f.write("var FSHADER_SOURCE =\n" + js_strings(frag) + "\n\n")
            f.write("function main() {\n  var canvas = document.getElementById('webgl');\n"
                    "  var gl = getWebGLContext(canvas);\n"
                    "  if (!initShaders(gl, VSHADER_SOURCE, FSHADER_SOURCE)) return;\n}\n")
    elif form == "html":
        with open(os.path.join(d, "index.html"), "w") as f:
            f.write("<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>" + name + "</title>\n")
            f.write("<script id=\"vertex-shader\" type=\"x-shader/x-vertex\">" + vert + "</script>\n")
            f.write("<script id=\"fragment-shader\" type=\"x-shader/x-fragment\">" + frag + "</script>\n")
            f.write("<script src=\"../Common/initShaders.js\"></script>\n<script src=\"shaded.js\"></script>\n")
            f.write("</head><body><canvas id=\"gl-canvas\" width=\"512\" height=\"512\"></canvas></body></html>\n")


# ---------------------------------------------------------------------------------------------
# A. WebGL Guide, directional light, diffuse per vertex (LightedCube_ambient style)
A = "guide-ch08-directional-per-vertex"
A_VERT = """// LightedCube_ambient: diffuse and ambient reflection of a directional light, per vertex
attribute vec4 a_Position;
attribute vec4 a_Color;
attribute vec4 a_Normal;
uniform mat4 u_MvpMatrix;
uniform mat4 u_ModelMatrix;
uniform mat4 u_NormalMatrix;
uniform vec3 u_LightColor;
uniform vec3 u_LightDirection;
uniform vec3 u_AmbientLight;
varying vec4 v_Color;
void main() {
  gl_Position = u_MvpMatrix * a_Position;
  vec3 normal = normalize(vec3(u_NormalMatrix * a_Normal));
  float nDotL = max(dot(u_LightDirection, normal), 0.0);
  vec3 diffuse = u_LightColor * a_Color.rgb * nDotL;
  vec3 ambient = u_AmbientLight * a_Color.rgb;
  v_Color = vec4(diffuse + ambient, a_Color.a);
}
"""
A_FRAG = """#ifdef GL_ES
precision mediump float;
#endif
varying vec4 v_Color;
void main() {
  gl_FragColor = v_Color;
}
"""
# another hand: clamp(), its own names, the ambient first, highp
A2_VERT = """// Lab 3, directional light (Gouraud)
attribute vec4 a_Position;
attribute vec4 a_Normal;
attribute vec4 a_Color;
uniform mat4 u_MvpMatrix;
uniform mat4 u_NormalMatrix;
uniform vec3 u_LightDirection;   // normalised by the JavaScript
uniform vec3 u_DiffuseLight;
uniform vec3 u_AmbientLight;
varying vec3 v_Shade;
void main() {
  vec4 n4 = u_NormalMatrix * vec4(a_Normal.xyz, 0.0);
  vec3 n = normalize(n4.xyz);
  vec3 shade = u_AmbientLight * a_Color.rgb;
  shade += u_DiffuseLight * a_Color.rgb * clamp(dot(n, u_LightDirection), 0.0, 1.0);
  v_Shade = shade;
  gl_Position = u_MvpMatrix * a_Position;
}
"""
A2_FRAG = """precision highp float;
varying vec3 v_Shade;
void main() { gl_FragColor = vec4(v_Shade, 1.0); }
"""
write(A, "good_book", A_VERT, A_FRAG)
write(A, "good_clamp_own_names", A2_VERT, A2_FRAG)
write(A, "good_js", A_VERT, A_FRAG, form="js")
a_wrong = {
    "light_negated": [("dot(u_LightDirection, normal)", "dot(-u_LightDirection, normal)")],
    "ndotl_unclamped": [("max(dot(u_LightDirection, normal), 0.0)", "dot(u_LightDirection, normal)")],
    "model_matrix_for_normals": [("normalize(vec3(u_NormalMatrix * a_Normal))",
                                  "normalize(vec3(u_ModelMatrix * vec4(a_Normal.xyz, 0.0)))")],
    "normal_not_transformed": [("normalize(vec3(u_NormalMatrix * a_Normal))", "normalize(a_Normal.xyz)")],
    "normal_as_point": [("normalize(vec3(u_NormalMatrix * a_Normal))",
                         "normalize(vec3(u_ModelMatrix * vec4(a_Normal.xyz, 1.0)))")],
    "normal_not_normalised": [("normalize(vec3(u_NormalMatrix * a_Normal))", "vec3(u_NormalMatrix * a_Normal)")],
    "half_lambert": [("max(dot(u_LightDirection, normal), 0.0)", "0.5 * dot(u_LightDirection, normal) + 0.5")],
    "ambient_without_base": [("vec3 ambient = u_AmbientLight * a_Color.rgb;", "vec3 ambient = u_AmbientLight;")],
    "diffuse_without_base": [("vec3 diffuse = u_LightColor * a_Color.rgb * nDotL;", "vec3 diffuse = u_LightColor * nDotL;")],
    "base_colour_ignored": [("  gl_Position = u_MvpMatrix * a_Position;\n",
                             "  gl_Position = u_MvpMatrix * a_Position;\n  vec4 color = vec4(1.0, 1.0, 1.0, 1.0);  // white\n"),
                            ("u_LightColor * a_Color.rgb * nDotL", "u_LightColor * color.rgb * nDotL"),
                            ("u_AmbientLight * a_Color.rgb", "u_AmbientLight * color.rgb"),
                            ("a_Color.a);", "color.a);")],
    "directional_as_point": [("float nDotL = max(dot(u_LightDirection, normal), 0.0);",
                              "vec3 lightDirection = normalize(u_LightDirection - vec3(u_ModelMatrix * a_Position));\n"
                              "  float nDotL = max(dot(lightDirection, normal), 0.0);")],
    "no_ambient": [("v_Color = vec4(diffuse + ambient, a_Color.a);", "v_Color = vec4(diffuse, a_Color.a);")],
}
for m, e in a_wrong.items():
    write(A, "wrong_" + m, edit(A_VERT, e), A_FRAG)
# the same mistakes in the other hand's code
write(A, "wrong_light_negated__own_names", edit(A2_VERT, [("dot(n, u_LightDirection)", "dot(n, -u_LightDirection)")]), A2_FRAG)
# lit per fragment where the assignment asks per vertex
A_PF_VERT = """attribute vec4 a_Position;
attribute vec4 a_Color;
attribute vec4 a_Normal;
uniform mat4 u_MvpMatrix;
uniform mat4 u_NormalMatrix;
varying vec3 v_Normal;
varying vec4 v_Color;
void main() {
  gl_Position = u_MvpMatrix * a_Position;
  v_Normal = normalize(vec3(u_NormalMatrix * a_Normal));
  v_Color = a_Color;
}
"""
A_PF_FRAG = """precision highp float;
uniform vec3 u_LightColor;
uniform vec3 u_LightDirection;
uniform vec3 u_AmbientLight;
varying vec3 v_Normal;
varying vec4 v_Color;
void main() {
  vec3 normal = normalize(v_Normal);
  float nDotL = max(dot(u_LightDirection, normal), 0.0);
  gl_FragColor = vec4(u_LightColor * v_Color.rgb * nDotL + u_AmbientLight * v_Color.rgb, v_Color.a);
}
"""
write(A, "wrong_per_fragment_lighting", A_PF_VERT, A_PF_FRAG)

# ---------------------------------------------------------------------------------------------
# B. WebGL Guide, point light, diffuse per vertex (PointLightedCube style)
B = "guide-ch08-point-per-vertex"
B_VERT = """// PointLightedCube: a point light, diffuse and ambient, per vertex
attribute vec4 a_Position;
attribute vec4 a_Color;
attribute vec4 a_Normal;
uniform mat4 u_MvpMatrix;
uniform mat4 u_ModelMatrix;
uniform mat4 u_NormalMatrix;
uniform vec3 u_LightColor;
uniform vec3 u_LightPosition;
uniform vec3 u_AmbientLight;
varying vec4 v_Color;
void main() {
  gl_Position = u_MvpMatrix * a_Position;
  vec3 normal = normalize(vec3(u_NormalMatrix * a_Normal));
  vec4 vertexPosition = u_ModelMatrix * a_Position;
  vec3 lightDirection = normalize(u_LightPosition - vec3(vertexPosition));
  float nDotL = max(dot(lightDirection, normal), 0.0);
  vec3 diffuse = u_LightColor * a_Color.rgb * nDotL;
  vec3 ambient = u_AmbientLight * a_Color.rgb;
  v_Color = vec4(diffuse + ambient, a_Color.a);
}
"""
B_FRAG = A_FRAG
B2_VERT = """// Point light per vertex, world space
attribute vec4 a_Position, a_Normal, a_Color;
uniform mat4 u_MvpMatrix, u_ModelMatrix, u_NormalMatrix;
uniform vec3 u_LightPosition, u_LightColor, u_AmbientLight;
varying lowp vec4 v_Color;
vec3 lambert(vec3 p, vec3 n, vec3 base) {
  vec3 l = normalize(u_LightPosition - p);
  return base * (u_AmbientLight + u_LightColor * max(0.0, dot(n, l)));
}
void main() {
  vec3 p = (u_ModelMatrix * a_Position).xyz;
  vec3 n = normalize((u_NormalMatrix * vec4(a_Normal.xyz, 0.0)).xyz);
  v_Color = vec4(lambert(p, n, a_Color.rgb), 1.0);
  gl_Position = u_MvpMatrix * a_Position;
}
"""
B2_FRAG = """precision mediump float;
varying lowp vec4 v_Color;
void main() { gl_FragColor = v_Color; }
"""
write(B, "good_book", B_VERT, B_FRAG, form="js")
write(B, "good_function", B2_VERT, B2_FRAG)
b_wrong = {
    "point_light_as_direction": [("normalize(u_LightPosition - vec3(vertexPosition))", "normalize(u_LightPosition)")],
    "light_not_normalised": [("normalize(u_LightPosition - vec3(vertexPosition))", "u_LightPosition - vec3(vertexPosition)")],
    "position_not_transformed": [("normalize(u_LightPosition - vec3(vertexPosition))", "normalize(u_LightPosition - vec3(a_Position))")],
    "light_negated": [("normalize(u_LightPosition - vec3(vertexPosition))", "normalize(vec3(vertexPosition) - u_LightPosition)")],
    "model_matrix_for_normals": [("normalize(vec3(u_NormalMatrix * a_Normal))",
                                  "normalize(vec3(u_ModelMatrix * vec4(a_Normal.xyz, 0.0)))")],
    # a_Normal arrives with three components, so its w is 1: the model matrix's translation leaks in
    "normal_as_point__model_times_a_normal": [("normalize(vec3(u_NormalMatrix * a_Normal))",
                                               "normalize(vec3(u_ModelMatrix * a_Normal))")],
    "normal_not_transformed": [("normalize(vec3(u_NormalMatrix * a_Normal))", "normalize(vec3(a_Normal))")],
    "ndotl_unclamped": [("max(dot(lightDirection, normal), 0.0)", "dot(lightDirection, normal)")],
    "diffuse_without_base": [("vec3 diffuse = u_LightColor * a_Color.rgb * nDotL;", "vec3 diffuse = u_LightColor * nDotL;")],
    "half_lambert": [("max(dot(lightDirection, normal), 0.0)", "dot(lightDirection, normal) * 0.5 + 0.5")],
}
for m, e in b_wrong.items():
    write(B, "wrong_" + m, edit(B_VERT, e), B_FRAG)
write(B, "wrong_point_light_as_direction__function",
      edit(B2_VERT, [("normalize(u_LightPosition - p)", "normalize(u_LightPosition)")]), B2_FRAG)

# ---------------------------------------------------------------------------------------------
# C. WebGL Guide, point light, diffuse per fragment (PointLightedCube_perFragment style)
C = "guide-ch08-point-per-fragment"
C_VERT = """// PointLightedCube_perFragment
attribute vec4 a_Position;
attribute vec4 a_Color;
attribute vec4 a_Normal;
uniform mat4 u_MvpMatrix;
uniform mat4 u_ModelMatrix;
uniform mat4 u_NormalMatrix;
varying vec4 v_Color;
varying vec3 v_Normal;
varying vec3 v_Position;
void main() {
  gl_Position = u_MvpMatrix * a_Position;
  v_Position = vec3(u_ModelMatrix * a_Position);
  v_Normal = normalize(vec3(u_NormalMatrix * a_Normal));
  v_Color = a_Color;
}
"""
C_FRAG = """#ifdef GL_ES
precision highp float;
#endif
uniform vec3 u_LightColor;
uniform vec3 u_LightPosition;
uniform vec3 u_AmbientLight;
varying vec3 v_Normal;
varying vec3 v_Position;
varying vec4 v_Color;
void main() {
  vec3 normal = normalize(v_Normal);
  vec3 lightDirection = normalize(u_LightPosition - v_Position);
  float nDotL = max(dot(lightDirection, normal), 0.0);
  vec3 diffuse = u_LightColor * v_Color.rgb * nDotL;
  vec3 ambient = u_AmbientLight * v_Color.rgb;
  gl_FragColor = vec4(diffuse + ambient, v_Color.a);
}
"""
C2_VERT = """attribute vec4 a_Position;
attribute vec4 a_Normal;
attribute vec4 a_Color;
uniform mat4 u_MvpMatrix;
uniform mat4 u_ModelMatrix;
uniform mat4 u_NormalMatrix;
varying vec3 fragPos;
varying vec3 fragNormal;
varying vec3 fragColor;
void main() {
  vec4 world = u_ModelMatrix * a_Position;
  fragPos = world.xyz;
  fragNormal = mat3(u_NormalMatrix) * a_Normal.xyz;
  fragColor = a_Color.rgb;
  gl_Position = u_MvpMatrix * a_Position;
}
"""
C2_FRAG = """precision highp float;
uniform vec3 u_LightPosition;
uniform vec3 u_LightColor;
uniform vec3 u_AmbientLight;
varying vec3 fragPos;
varying vec3 fragNormal;
varying vec3 fragColor;
void main() {
  vec3 N = normalize(fragNormal);
  vec3 L = normalize(u_LightPosition - fragPos);
  float lambert = max(dot(N, L), 0.0);
  vec3 rgb = fragColor * u_AmbientLight + fragColor * u_LightColor * lambert;
  gl_FragColor = vec4(rgb, 1.0);
}
"""
write(C, "good_book", C_VERT, C_FRAG)
write(C, "good_own_names", C2_VERT, C2_FRAG)
c_wrong_frag = {
    "normal_not_renormalised": [("vec3 normal = normalize(v_Normal);", "vec3 normal = v_Normal;")],
    "light_not_normalised": [("normalize(u_LightPosition - v_Position)", "u_LightPosition - v_Position")],
    "ambient_without_base": [("vec3 ambient = u_AmbientLight * v_Color.rgb;", "vec3 ambient = u_AmbientLight;")],
    "point_light_as_direction": [("normalize(u_LightPosition - v_Position)", "normalize(u_LightPosition)")],
    "base_colour_ignored": [("u_LightColor * v_Color.rgb * nDotL", "u_LightColor * nDotL"),
                            ("u_AmbientLight * v_Color.rgb", "u_AmbientLight")],
}
for m, e in c_wrong_frag.items():
    write(C, "wrong_" + m, C_VERT, edit(C_FRAG, e))
c_wrong_vert = {
    "position_not_transformed": [("v_Position = vec3(u_ModelMatrix * a_Position);", "v_Position = vec3(a_Position);")],
    "model_matrix_for_normals": [("normalize(vec3(u_NormalMatrix * a_Normal))",
                                  "normalize(mat3(u_ModelMatrix) * a_Normal.xyz)")],
    "normal_as_point": [("normalize(vec3(u_NormalMatrix * a_Normal))",
                         "normalize(vec3(u_ModelMatrix * vec4(a_Normal.xyz, 1.0)))")],
}
for m, e in c_wrong_vert.items():
    write(C, "wrong_" + m, edit(C_VERT, e), C_FRAG)
write(C, "wrong_normal_not_normalised__own_names", C2_VERT, edit(C2_FRAG, [("normalize(fragNormal)", "fragNormal")]))
# the light vector normalised in the vertex shader and interpolated
C_LV_VERT = edit(C_VERT, [("uniform mat4 u_NormalMatrix;\n", "uniform mat4 u_NormalMatrix;\nuniform vec3 u_LightPosition;\nvarying vec3 v_LightDir;\n"),
                          ("  v_Color = a_Color;\n", "  v_Color = a_Color;\n  v_LightDir = normalize(u_LightPosition - v_Position);\n")])
C_LV_FRAG = edit(C_FRAG, [("varying vec4 v_Color;\n", "varying vec4 v_Color;\nvarying vec3 v_LightDir;\n"),
                          ("normalize(u_LightPosition - v_Position)", "normalize(v_LightDir)")])
write(C, "wrong_light_vector_per_vertex", C_LV_VERT, C_LV_FRAG)
# Gouraud where per fragment is asked: the book's per-vertex program
write(C, "wrong_per_vertex_lighting", B_VERT, B_FRAG)

# ---------------------------------------------------------------------------------------------
# D. Phong per fragment, point light with a distance term (a course lab after the Guide)
D = "guide-phong-point-per-fragment"
D_VERT = C_VERT
D_FRAG = """#ifdef GL_ES
precision highp float;
#endif
uniform vec3 u_LightColor;
uniform vec3 u_LightPosition;
uniform vec3 u_AmbientLight;
uniform vec3 u_SpecularLight;
uniform float u_Shininess;
uniform vec3 u_EyePosition;
uniform vec3 u_Attenuation;
varying vec3 v_Normal;
varying vec3 v_Position;
varying vec4 v_Color;
void main() {
  vec3 N = normalize(v_Normal);
  vec3 toLight = u_LightPosition - v_Position;
  float d = length(toLight);
  vec3 L = toLight / d;
  vec3 V = normalize(u_EyePosition - v_Position);
  float nDotL = max(dot(N, L), 0.0);
  float att = 1.0 / (u_Attenuation.x + u_Attenuation.y * d + u_Attenuation.z * d * d);
  vec3 spec = vec3(0.0);
  if (nDotL > 0.0) {
    vec3 R = reflect(-L, N);
    spec = u_SpecularLight * pow(max(dot(R, V), 0.0), u_Shininess);
  }
  vec3 color = u_AmbientLight * v_Color.rgb + att * (u_LightColor * v_Color.rgb * nDotL + spec);
  gl_FragColor = vec4(color, v_Color.a);
}
"""
D2_FRAG = """precision highp float;
uniform vec3 u_LightPosition, u_LightColor, u_AmbientLight, u_SpecularLight, u_EyePosition, u_Attenuation;
uniform float u_Shininess;
varying vec3 v_Normal, v_Position;
varying vec4 v_Color;
float falloff(float d) { return 1.0 / dot(u_Attenuation, vec3(1.0, d, d * d)); }
void main() {
  vec3 n = normalize(v_Normal);
  vec3 l = normalize(u_LightPosition - v_Position);
  vec3 v = normalize(u_EyePosition - v_Position);
  float lambert = dot(n, l);
  vec3 result = u_AmbientLight * v_Color.rgb;
  if (lambert > 0.0) {
    float s = pow(max(dot(reflect(-l, n), v), 0.0), u_Shininess);
    result += falloff(distance(u_LightPosition, v_Position)) * (lambert * u_LightColor * v_Color.rgb + s * u_SpecularLight);
  }
  gl_FragColor = vec4(result, v_Color.a);
}
"""
write(D, "good_lab", D_VERT, D_FRAG)
write(D, "good_function", D_VERT, D2_FRAG)
d_wrong = {
    "linear_distance_term": [("u_Attenuation.z * d * d", "u_Attenuation.z * d")],
    "no_attenuation": [("float att = 1.0 / (u_Attenuation.x + u_Attenuation.y * d + u_Attenuation.z * d * d);", "float att = 1.0;")],
    "attenuation_on_ambient": [("vec3 color = u_AmbientLight * v_Color.rgb + att * (", "vec3 color = att * (u_AmbientLight * v_Color.rgb + ")],
    "specular_tinted": [("spec = u_SpecularLight * pow(", "spec = v_Color.rgb * u_SpecularLight * pow(")],
    "reflect_sign": [("reflect(-L, N)", "reflect(L, N)")],
    "view_reversed": [("normalize(u_EyePosition - v_Position)", "normalize(v_Position - u_EyePosition)")],
    "specular_not_gated": [("if (nDotL > 0.0) {", "{")],
    "phong_blinn_swapped": [("vec3 R = reflect(-L, N);\n    spec = u_SpecularLight * pow(max(dot(R, V), 0.0), u_Shininess);",
                             "vec3 H = normalize(L + V);\n    spec = u_SpecularLight * pow(max(dot(N, H), 0.0), u_Shininess);")],
    "no_specular": [("vec3 color = u_AmbientLight * v_Color.rgb + att * (u_LightColor * v_Color.rgb * nDotL + spec);",
                     "vec3 color = u_AmbientLight * v_Color.rgb + att * (u_LightColor * v_Color.rgb * nDotL);")],
    "light_not_normalised": [("vec3 L = toLight / d;", "vec3 L = toLight;")],
}
for m, e in d_wrong.items():
    write(D, "wrong_" + m, D_VERT, edit(D_FRAG, e))
write(D, "wrong_view_reversed__function", D_VERT, edit(D2_FRAG, [("normalize(u_EyePosition - v_Position)", "normalize(v_Position - u_EyePosition)")]))
write(D, "wrong_normal_not_renormalised", D_VERT, edit(D_FRAG, [("vec3 N = normalize(v_Normal);", "vec3 N = v_Normal;")]))

# ---------------------------------------------------------------------------------------------
# E. Blinn-Phong per fragment (the same lab with the half vector)
E = "guide-blinn-point-per-fragment"
E_FRAG = edit(D_FRAG, [("vec3 R = reflect(-L, N);\n    spec = u_SpecularLight * pow(max(dot(R, V), 0.0), u_Shininess);",
                        "vec3 H = normalize(L + V);\n    spec = u_SpecularLight * pow(max(dot(N, H), 0.0), u_Shininess);")])
write(E, "good_lab", D_VERT, E_FRAG)
write(E, "wrong_half_vector_unnormalised", D_VERT, edit(E_FRAG, [("vec3 H = normalize(L + V);", "vec3 H = L + V;")]))
write(E, "wrong_half_vector_from_unnormalised", D_VERT,
      edit(E_FRAG, [("vec3 H = normalize(L + V);", "vec3 H = normalize(toLight + (u_EyePosition - v_Position));")]))
write(E, "wrong_phong_blinn_swapped", D_VERT, D_FRAG)
write(E, "wrong_specular_not_gated", D_VERT, edit(E_FRAG, [("if (nDotL > 0.0) {", "{")]))

# ---------------------------------------------------------------------------------------------
# F. Phong with the handout's constants in the GLSL (k_s 0.5, shininess 32, white specular light)
F = "guide-phong-constants"
F_FRAG = """precision highp float;
uniform vec3 u_LightColor;
uniform vec3 u_LightPosition;
uniform vec3 u_AmbientLight;
uniform vec3 u_EyePosition;
varying vec3 v_Normal;
varying vec3 v_Position;
varying vec4 v_Color;
const float ks = 0.5;
const float shininess = 32.0;
const vec3 specularLight = vec3(1.0, 1.0, 1.0);
void main() {
  vec3 N = normalize(v_Normal);
  vec3 L = normalize(u_LightPosition - v_Position);
  vec3 V = normalize(u_EyePosition - v_Position);
  float nDotL = max(dot(N, L), 0.0);
  vec3 spec = vec3(0.0);
  if (nDotL > 0.0) spec = ks * specularLight * pow(max(dot(reflect(-L, N), V), 0.0), shininess);
  gl_FragColor = vec4(u_AmbientLight * v_Color.rgb + u_LightColor * v_Color.rgb * nDotL + spec, v_Color.a);
}
"""
write(F, "good_constants", D_VERT, F_FRAG)
write(F, "wrong_view_reversed", D_VERT, edit(F_FRAG, [("normalize(u_EyePosition - v_Position)", "normalize(v_Position - u_EyePosition)")]))
write(F, "wrong_specular_tinted", D_VERT, edit(F_FRAG, [("spec = ks * specularLight", "spec = ks * v_Color.rgb * specularLight")]))

# ---------------------------------------------------------------------------------------------
# G. Angel & Shreiner chapter 6, Blinn-Phong per fragment in eye space (GLSL ES 3.00)
G = "angel-ch6-per-fragment"
G_VERT = """#version 300 es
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
  vec3 pos = (uModelViewMatrix * aPosition).xyz;
  if (uLightPosition.w == 0.0) L = uLightPosition.xyz;
  else L = uLightPosition.xyz - pos;
  E = -pos;
  N = uNormalMatrix * aNormal.xyz;
  gl_Position = uProjectionMatrix * uModelViewMatrix * aPosition;
}
"""
G_FRAG = """#version 300 es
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
"""
G2_FRAG = """#version 300 es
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
"""
write(G, "good_book", G_VERT, G_FRAG, form="html")
write(G, "good_aliases_mediump", G_VERT, G2_FRAG)
g_wrong_vert = {
    "light_negated": [("else L = uLightPosition.xyz - pos;", "else L = pos - uLightPosition.xyz;"),
                      ("if (uLightPosition.w == 0.0) L = uLightPosition.xyz;", "if (uLightPosition.w == 0.0) L = -uLightPosition.xyz;")],
    "view_reversed": [("E = -pos;", "E = pos;")],
    "normal_not_transformed": [("N = uNormalMatrix * aNormal.xyz;", "N = aNormal.xyz;")],
    "position_not_transformed": [("vec3 pos = (uModelViewMatrix * aPosition).xyz;", "vec3 pos = aPosition.xyz;")],
    "directional_as_point": [("if (uLightPosition.w == 0.0) L = uLightPosition.xyz;\n  else L = uLightPosition.xyz - pos;",
                              "L = uLightPosition.xyz - pos;")],
    "model_matrix_for_normals": [("N = uNormalMatrix * aNormal.xyz;", "N = (uModelViewMatrix * vec4(aNormal.xyz, 0.0)).xyz;")],
}
for m, e in g_wrong_vert.items():
    write(G, "wrong_" + m, edit(G_VERT, e), G_FRAG)
g_wrong_frag = {
    "specular_not_gated": [("  if (dot(l, n) < 0.0) specular = vec4(0.0, 0.0, 0.0, 1.0);\n", "")],
    "half_lambert": [("float Kd = max(dot(l, n), 0.0);", "float Kd = 0.5 * dot(l, n) + 0.5;")],
    "no_ambient": [("fColor = uAmbientProduct + diffuse + specular;", "fColor = diffuse + specular;")],
    "ndotl_unclamped": [("float Kd = max(dot(l, n), 0.0);", "float Kd = dot(l, n);")],
    "half_vector_from_unnormalised": [("vec3 h = normalize(l + e);", "vec3 h = normalize(L + E);")],
    "half_vector_unnormalised": [("vec3 h = normalize(l + e);", "vec3 h = l + e;")],
}
for m, e in g_wrong_frag.items():
    write(G, "wrong_" + m, G_VERT, edit(G_FRAG, e))
G_LV_VERT = edit(G_VERT, [("else L = uLightPosition.xyz - pos;", "else L = normalize(uLightPosition.xyz - pos);")])
write(G, "wrong_light_vector_per_vertex", G_LV_VERT, G_FRAG)
# lit per vertex where per fragment is asked: the per-vertex program of H
G_PV_VERT = """#version 300 es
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
  vec3 N = normalize(uNormalMatrix * aNormal.xyz);
  float Kd = max(dot(L, N), 0.0);
  vec4 diffuse = Kd * uDiffuseProduct;
  float Ks = pow(max(dot(N, H), 0.0), uShininess);
  vec4 specular = Ks * uSpecularProduct;
  if (dot(L, N) < 0.0) specular = vec4(0.0, 0.0, 0.0, 1.0);
  vColor = uAmbientProduct + diffuse + specular;
  vColor.a = 1.0;
  gl_Position = uProjectionMatrix * uModelViewMatrix * aPosition;
}
"""
G_PV_FRAG = """#version 300 es
precision mediump float;
in vec4 vColor;
out vec4 fColor;
void main() { fColor = vColor; }
"""
write(G, "wrong_per_vertex_lighting", G_PV_VERT, G_PV_FRAG)

# ---------------------------------------------------------------------------------------------
# H. Angel & Shreiner chapter 6, Blinn-Phong per vertex
H = "angel-ch6-per-vertex"
write(H, "good_book", G_PV_VERT, G_PV_FRAG, form="html")
write(H, "wrong_per_fragment_lighting", G_VERT, G_FRAG)
write(H, "wrong_ndotl_unclamped", edit(G_PV_VERT, [("float Kd = max(dot(L, N), 0.0);", "float Kd = dot(L, N);")]), G_PV_FRAG)
write(H, "wrong_light_negated", edit(G_PV_VERT, [("normalize(uLightPosition.xyz);", "normalize(-uLightPosition.xyz);"),
                                                 ("normalize(uLightPosition.xyz - pos);", "normalize(pos - uLightPosition.xyz);")]), G_PV_FRAG)
write(H, "wrong_model_matrix_for_normals",
      edit(G_PV_VERT, [("normalize(uNormalMatrix * aNormal.xyz)", "normalize((uModelViewMatrix * vec4(aNormal.xyz, 0.0)).xyz)")]), G_PV_FRAG)
write(H, "wrong_view_reversed", edit(G_PV_VERT, [("vec3 E = normalize(-pos);", "vec3 E = normalize(pos);")]), G_PV_FRAG)


if __name__ == "__main__":
    count = sum(len(os.listdir(os.path.join(HERE, d))) for d in os.listdir(HERE) if os.path.isdir(os.path.join(HERE, d)))
    print(f"{count} submissions written under {HERE}")
