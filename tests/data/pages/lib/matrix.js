// A small column-major 4x4 matrix and 3-vector library written for shadecheck's tests, with the
// method names course pages use (the WebGL Programming Guide's conventions): every set* method
// replaces the matrix, every other one multiplies it on the right.
function Matrix4(src) {
  this.elements = new Float32Array(16);
  if (src && src.elements) this.elements.set(src.elements);
  else this.setIdentity();
}
Matrix4.prototype.setIdentity = function () {
  const e = this.elements;
  e.fill(0);
  e[0] = e[5] = e[10] = e[15] = 1;
  return this;
};
Matrix4.prototype.set = function (m) { this.elements.set(m.elements); return this; };
Matrix4.prototype.setProduct = function (a, b) {
  const r = new Float32Array(16);
  for (let col = 0; col < 4; col++)
    for (let row = 0; row < 4; row++) {
      let s = 0;
      for (let k = 0; k < 4; k++) s += a[k * 4 + row] * b[col * 4 + k];
      r[col * 4 + row] = s;
    }
  this.elements.set(r);
  return this;
};
Matrix4.prototype.multiply = function (m) { return this.setProduct(this.elements, m.elements); };
Matrix4.prototype.concat = Matrix4.prototype.multiply;
Matrix4.prototype.setTranslate = function (x, y, z) {
  this.setIdentity();
  this.elements[12] = x; this.elements[13] = y; this.elements[14] = z;
  return this;
};
Matrix4.prototype.translate = function (x, y, z) { return this.multiply(new Matrix4().setTranslate(x, y, z)); };
Matrix4.prototype.setScale = function (x, y, z) {
  this.setIdentity();
  this.elements[0] = x; this.elements[5] = y; this.elements[10] = z;
  return this;
};
Matrix4.prototype.scale = function (x, y, z) { return this.multiply(new Matrix4().setScale(x, y, z)); };
Matrix4.prototype.setRotate = function (degrees, x, y, z) {
  const a = degrees * Math.PI / 180, len = Math.hypot(x, y, z);
  x /= len; y /= len; z /= len;
  const c = Math.cos(a), s = Math.sin(a), t = 1 - c, e = this.elements;
  this.setIdentity();
  e[0] = t * x * x + c;     e[4] = t * x * y - s * z; e[8] = t * x * z + s * y;
  e[1] = t * x * y + s * z; e[5] = t * y * y + c;     e[9] = t * y * z - s * x;
  e[2] = t * x * z - s * y; e[6] = t * y * z + s * x; e[10] = t * z * z + c;
  return this;
};
Matrix4.prototype.rotate = function (degrees, x, y, z) { return this.multiply(new Matrix4().setRotate(degrees, x, y, z)); };
Matrix4.prototype.setPerspective = function (fovy, aspect, near, far) {
  const f = 1 / Math.tan(fovy * Math.PI / 360), e = this.elements;
  e.fill(0);
  e[0] = f / aspect;
  e[5] = f;
  e[10] = -(far + near) / (far - near);
  e[11] = -1;
  e[14] = -2 * far * near / (far - near);
  return this;
};
Matrix4.prototype.perspective = function (fovy, aspect, near, far) {
  return this.multiply(new Matrix4().setPerspective(fovy, aspect, near, far));
};
Matrix4.prototype.setLookAt = function (ex, ey, ez, cx, cy, cz, ux, uy, uz) {
  let fx = cx - ex, fy = cy - ey, fz = cz - ez;
  const fl = Math.hypot(fx, fy, fz);
  fx /= fl; fy /= fl; fz /= fl;
  let sx = fy * uz - fz * uy, sy = fz * ux - fx * uz, sz = fx * uy - fy * ux;
  const sl = Math.hypot(sx, sy, sz);
  sx /= sl; sy /= sl; sz /= sl;
  const vx = sy * fz - sz * fy, vy = sz * fx - sx * fz, vz = sx * fy - sy * fx, e = this.elements;
  this.setIdentity();
  e[0] = sx; e[4] = sy; e[8] = sz;
  e[1] = vx; e[5] = vy; e[9] = vz;
  e[2] = -fx; e[6] = -fy; e[10] = -fz;
  return this.translate(-ex, -ey, -ez);
};
Matrix4.prototype.lookAt = function (ex, ey, ez, cx, cy, cz, ux, uy, uz) {
  return this.multiply(new Matrix4().setLookAt(ex, ey, ez, cx, cy, cz, ux, uy, uz));
};
Matrix4.prototype.transpose = function () {
  const e = this.elements;
  for (let i = 0; i < 4; i++)
    for (let j = i + 1; j < 4; j++) { const t = e[i * 4 + j]; e[i * 4 + j] = e[j * 4 + i]; e[j * 4 + i] = t; }
  return this;
};
// The inverse by Gauss-Jordan elimination with partial pivoting (in doubles)
Matrix4.prototype.setInverseOf = function (m) {
  const a = Array.from(m.elements), inv = [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1];
  const at = (M, r, c) => M[c * 4 + r];
  const put = (M, r, c, v) => { M[c * 4 + r] = v; };
  for (let c = 0; c < 4; c++) {
    let p = c;
    for (let r = c + 1; r < 4; r++) if (Math.abs(at(a, r, c)) > Math.abs(at(a, p, c))) p = r;
    if (at(a, p, c) === 0) return this;
    for (let k = 0; k < 4; k++) {
      let t = at(a, c, k); put(a, c, k, at(a, p, k)); put(a, p, k, t);
      t = at(inv, c, k); put(inv, c, k, at(inv, p, k)); put(inv, p, k, t);
    }
    const d = at(a, c, c);
    for (let k = 0; k < 4; k++) { put(a, c, k, at(a, c, k) / d); put(inv, c, k, at(inv, c, k) / d); }
    for (let r = 0; r < 4; r++) {
      if (r === c) continue;
      const f = at(a, r, c);
      for (let k = 0; k < 4; k++) { put(a, r, k, at(a, r, k) - f * at(a, c, k)); put(inv, r, k, at(inv, r, k) - f * at(inv, c, k)); }
    }
  }
  this.elements.set(inv);
  return this;
};
Matrix4.prototype.invert = function () { return this.setInverseOf(this); };

function Vector3(v) {
  this.elements = new Float32Array(3);
  if (v) this.elements.set(v);
}
Vector3.prototype.normalize = function () {
  const e = this.elements, l = Math.hypot(e[0], e[1], e[2]);
  if (l > 0) { e[0] /= l; e[1] /= l; e[2] /= l; }
  return this;
};
