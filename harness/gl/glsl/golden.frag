// shadecheck's golden fragment shader (see golden.vert for the #defines it takes).
#ifdef GL_ES
#ifdef SHADECHECK_MEDIUMP
precision mediump float;
#else
precision highp float;
#endif
#endif
#include_lighting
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
#ifdef PER_FRAGMENT
#ifdef VERTEX_COLOR
  vec4 base = v_Color;
#else
  vec4 base = vec4(u_Kd, u_Alpha);
#endif
  vec3 normal = v_Normal;
#ifdef TWO_SIDED
  if (!gl_FrontFacing) normal = -normal;
#endif
  gl_FragColor = vec4(illuminate(v_Position, normal, base.rgb), base.a);
#else
#ifdef TWO_SIDED
  gl_FragColor = gl_FrontFacing ? v_Front : v_Back;
#else
  gl_FragColor = v_Front;
#endif
#endif
}
