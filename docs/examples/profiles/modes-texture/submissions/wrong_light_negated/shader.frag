#ifdef GL_FRAGMENT_PRECISION_HIGH
precision highp float;
#else
precision mediump float;
#endif
uniform sampler2D u_Sampler;
uniform bool u_UseTexture;
uniform vec3 u_Color;
varying vec3 v_Light;
varying vec2 v_TexCoord;
void main() {
  vec3 base = u_Color;
  if (u_UseTexture) base *= texture2D(u_Sampler, v_TexCoord).rgb;
  gl_FragColor = vec4(v_Light * base, 1.0);
}
