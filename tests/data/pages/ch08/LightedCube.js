// A test page in the WebGL Programming Guide's conventions (chapter 8): a red cube lit by a white
// directional light, diffuse reflection per vertex. Written for shadecheck's tests.
var VSHADER_SOURCE =
  'attribute vec4 a_Position;\n' +
  'attribute vec4 a_Color;\n' +
  'attribute vec4 a_Normal;\n' +
  'uniform mat4 u_MvpMatrix;\n' +
  'uniform vec3 u_LightColor;\n' +
  'uniform vec3 u_LightDirection;\n' +
  'varying vec4 v_Color;\n' +
  'void main() {\n' +
  '  gl_Position = u_MvpMatrix * a_Position;\n' +
  '  vec3 n = normalize(a_Normal.xyz);\n' +
  '  float nDotL = max(dot(u_LightDirection, n), 0.0);\n' +
  '  v_Color = vec4(u_LightColor * a_Color.rgb * nDotL, a_Color.a);\n' +
  '}\n';

var FSHADER_SOURCE =
  'precision mediump float;\n' +
  'varying vec4 v_Color;\n' +
  'void main() {\n' +
  '  gl_FragColor = v_Color;\n' +
  '}\n';

function main() {
  var canvas = document.getElementById('webgl');
  var gl = getWebGLContext(canvas);
  if (!gl) { console.log('no WebGL'); return; }
  if (!initShaders(gl, VSHADER_SOURCE, FSHADER_SOURCE)) { console.log('shaders failed'); return; }
  var n = initVertexBuffers(gl);
  if (n < 0) { console.log('buffers failed'); return; }
  gl.clearColor(0.0, 0.0, 0.0, 1.0);
  gl.enable(gl.DEPTH_TEST);

  var u_MvpMatrix = gl.getUniformLocation(gl.program, 'u_MvpMatrix');
  var u_LightColor = gl.getUniformLocation(gl.program, 'u_LightColor');
  var u_LightDirection = gl.getUniformLocation(gl.program, 'u_LightDirection');

  gl.uniform3f(u_LightColor, 1.0, 1.0, 1.0);
  var lightDirection = new Vector3([0.5, 3.0, 4.0]);
  lightDirection.normalize();
  gl.uniform3fv(u_LightDirection, lightDirection.elements);

  var mvpMatrix = new Matrix4();
  mvpMatrix.setPerspective(30, canvas.width / canvas.height, 1, 100);
  mvpMatrix.lookAt(3, 3, 7, 0, 0, 0, 0, 1, 0);
  gl.uniformMatrix4fv(u_MvpMatrix, false, mvpMatrix.elements);

  gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
  gl.drawElements(gl.TRIANGLES, n, gl.UNSIGNED_BYTE, 0);
}

// Six faces of four vertices each, a normal per face
function initVertexBuffers(gl) {
  var faces = [  // normal, then two axes spanning the face
    [[0, 0, 1], [1, 0, 0], [0, 1, 0]], [[1, 0, 0], [0, 0, -1], [0, 1, 0]], [[0, 1, 0], [1, 0, 0], [0, 0, -1]],
    [[-1, 0, 0], [0, 0, 1], [0, 1, 0]], [[0, -1, 0], [1, 0, 0], [0, 0, 1]], [[0, 0, -1], [-1, 0, 0], [0, 1, 0]]
  ];
  var vertices = [], colors = [], normals = [], indices = [];
  faces.forEach(function (f, k) {
    var corners = [[1, 1], [-1, 1], [-1, -1], [1, -1]];
    corners.forEach(function (c) {
      for (var i = 0; i < 3; i++) vertices.push(f[0][i] + c[0] * f[1][i] + c[1] * f[2][i]);
      colors.push(1, 0, 0);
      normals.push(f[0][0], f[0][1], f[0][2]);
    });
    indices.push(4 * k, 4 * k + 1, 4 * k + 2, 4 * k, 4 * k + 2, 4 * k + 3);
  });
  if (!initArrayBuffer(gl, 'a_Position', new Float32Array(vertices), 3)) return -1;
  if (!initArrayBuffer(gl, 'a_Color', new Float32Array(colors), 3)) return -1;
  if (!initArrayBuffer(gl, 'a_Normal', new Float32Array(normals), 3)) return -1;
  var indexBuffer = gl.createBuffer();
  gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, indexBuffer);
  gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, new Uint8Array(indices), gl.STATIC_DRAW);
  return indices.length;
}

function initArrayBuffer(gl, attribute, data, num) {
  var buffer = gl.createBuffer();
  gl.bindBuffer(gl.ARRAY_BUFFER, buffer);
  gl.bufferData(gl.ARRAY_BUFFER, data, gl.STATIC_DRAW);
  var a = gl.getAttribLocation(gl.program, attribute);
  if (a < 0) { console.log('no attribute ' + attribute); return false; }
  gl.vertexAttribPointer(a, num, gl.FLOAT, false, 0, 0);
  gl.enableVertexAttribArray(a);
  return true;
}
