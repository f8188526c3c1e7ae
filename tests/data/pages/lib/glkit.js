// Context and program helpers written for shadecheck's tests, named as course pages name them
// (getWebGLContext, initShaders setting gl.program).
function getWebGLContext(canvas) {
  return canvas.getContext('webgl') || canvas.getContext('experimental-webgl');
}
function compileShader(gl, type, source) {
  const s = gl.createShader(type);
  gl.shaderSource(s, source);
  gl.compileShader(s);
  if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) {
    console.log('Failed to compile shader: ' + gl.getShaderInfoLog(s));
    gl.deleteShader(s);
    return null;
  }
  return s;
}
function initShaders(gl, vsource, fsource) {
  const vs = compileShader(gl, gl.VERTEX_SHADER, vsource), fs = compileShader(gl, gl.FRAGMENT_SHADER, fsource);
  if (!vs || !fs) return false;
  const p = gl.createProgram();
  gl.attachShader(p, vs);
  gl.attachShader(p, fs);
  gl.linkProgram(p);
  if (!gl.getProgramParameter(p, gl.LINK_STATUS)) {
    console.log('Failed to link program: ' + gl.getProgramInfoLog(p));
    return false;
  }
  gl.useProgram(p);
  gl.program = p;
  return true;
}
