precision highp float;
varying vec3 v_Shade;
void main() { gl_FragColor = vec4(v_Shade, 1.0); }
