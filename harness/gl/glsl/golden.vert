// shadecheck's golden vertex shader: the model of MODEL.md in GLSL, one source for every case.
// The harness puts the case's effect set in front of it as #defines (docs/golden.md):
//   NUM_LIGHTS n; AMBIENT, GLOBAL_AMBIENT, DIFFUSE, SPECULAR, BLINN, HAS_DIRECTIONAL, HAS_POINT,
//   ATTENUATION, TWO_SIDED, PER_FRAGMENT, VERTEX_COLOR.
// GLSL 1.10 / GLSL ES 1.00, so that it compiles unchanged on desktop compatibility contexts and
// on GLES 2 and 3. Profile "native" (world space).
#ifdef GL_ES
precision highp float;  // highp even for mediump cases: positions (and coverage) stay exact
#endif
#include_lighting
attribute vec3 a_Position;
attribute vec3 a_Normal;
#ifdef VERTEX_COLOR
attribute vec4 a_Color;
#endif
uniform mat4 u_MvpMatrix;
uniform mat4 u_ModelMatrix;
uniform mat3 u_NormalMatrix;
#ifdef PER_FRAGMENT
varying vec3 v_Position;
varying vec3 v_Normal;
#ifdef VERTEX_COLOR
varying vec4 v_Color;
#endif
#else
varying vec4 v_Front;
#ifdef TWO_SIDED
varying vec4 v_Back;
#endif
#endif

void main() {
  gl_Position = u_MvpMatrix * vec4(a_Position, 1.0);
  vec3 position = (u_ModelMatrix * vec4(a_Position, 1.0)).xyz;
  vec3 normal = normalize(u_NormalMatrix * a_Normal);
#ifdef VERTEX_COLOR
  vec4 base = a_Color;
#else
  vec4 base = vec4(u_Kd, u_Alpha);
#endif
#ifdef PER_FRAGMENT
  v_Position = position;
  v_Normal = normal;
#ifdef VERTEX_COLOR
  v_Color = base;
#endif
#else
  v_Front = vec4(illuminate(position, normal, base.rgb), base.a);
#ifdef TWO_SIDED
  v_Back = vec4(illuminate(position, -normal, base.rgb), base.a);
#endif
#endif
}
