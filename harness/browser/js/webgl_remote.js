// shadecheck's WebGL backend, the browser's half (harness/browser/src/webgl_backend.cpp is the
// other): one WebGL 2 context on a blank page, driven by batches of GL calls that the harness's
// renderer makes through a GL function table. A batch is an array of [op, args...]; it runs in
// order and returns the value of its last call. Objects are named by the harness (the integer
// names GL would give) and kept here; uniform locations get integer names of their own. Byte
// arrays (buffer data, float and int vectors, pixels) travel as base64, so that every bit of a
// float (NaN, infinities, the sign of zero) arrives as it left.
(() => {
  'use strict';
  const canvas = document.createElement('canvas');
  canvas.width = 1;
  canvas.height = 1;
  // Drawing goes to framebuffer objects: the canvas's own buffer is never read
  const gl = canvas.getContext('webgl2', {antialias: false, depth: false, stencil: false, preserveDrawingBuffer: false,
                                          failIfMajorPerformanceCaveat: false});
  if (!gl) return {error: 'the browser gives no WebGL 2 context'};
  const floatTargets = gl.getExtension('EXT_color_buffer_float') !== null;
  const debug = gl.getExtension('WEBGL_debug_renderer_info');

  const objects = new Map();
  const locations = new Map();
  let nextLocation = 1;
  const object = (name) => {
    if (!name) return null;
    const o = objects.get(name);
    if (o === undefined) throw new Error('no GL object named ' + name);
    return o;
  };
  const bytes = (text) => {
    const s = atob(text);
    const out = new Uint8Array(s.length);
    for (let i = 0; i < s.length; ++i) out[i] = s.charCodeAt(i);
    return out;
  };
  const base64 = (u8) => {
    let s = '';
    for (let i = 0; i < u8.length; i += 0x8000) s += String.fromCharCode.apply(null, u8.subarray(i, i + 0x8000));
    return btoa(s);
  };
  const floats = (text) => {
    const b = bytes(text);
    return new Float32Array(b.buffer, 0, b.length >> 2);
  };
  const ints = (text) => {
    const b = bytes(text);
    return new Int32Array(b.buffer, 0, b.length >> 2);
  };
  const location = (name) => (name > 0 ? locations.get(name) || null : null);
  const INFO_LOG_LENGTH = 0x8B84, ACTIVE_UNIFORM_MAX_LENGTH = 0x8B87, ACTIVE_ATTRIBUTE_MAX_LENGTH = 0x8B8A;
  const logLength = (log) => (log ? log.length + 1 : 0);
  const number = (v) => (typeof v === 'boolean' ? (v ? 1 : 0) : v === null || v === undefined ? 0 : v);
  const make = {
    buffer: () => gl.createBuffer(),
    framebuffer: () => gl.createFramebuffer(),
    renderbuffer: () => gl.createRenderbuffer(),
    texture: () => gl.createTexture(),
    vertexArray: () => gl.createVertexArray(),
  };
  const remove = {
    buffer: (o) => gl.deleteBuffer(o),
    framebuffer: (o) => gl.deleteFramebuffer(o),
    renderbuffer: (o) => gl.deleteRenderbuffer(o),
    texture: (o) => gl.deleteTexture(o),
    vertexArray: (o) => gl.deleteVertexArray(o),
    shader: (o) => gl.deleteShader(o),
    program: (o) => gl.deleteProgram(o),
  };

  const ops = {
    gen: (kind, name) => void objects.set(name, make[kind]()),
    del: (kind, name) => {
      const o = objects.get(name);
      if (o) remove[kind](o);
      objects.delete(name);
    },
    getError: () => gl.getError(),
    getParameter: (pname) => {
      const v = gl.getParameter(pname);
      return v && typeof v === 'object' && 'length' in v ? Array.from(v, number) : [number(v)];
    },
    viewport: (x, y, w, h) => gl.viewport(x, y, w, h),
    clearColor: (r, g, b, a) => gl.clearColor(r, g, b, a),
    clearDepth: (d) => gl.clearDepth(d),
    clear: (mask) => gl.clear(mask),
    enable: (cap) => gl.enable(cap),
    disable: (cap) => gl.disable(cap),
    depthFunc: (f) => gl.depthFunc(f),
    cullFace: (m) => gl.cullFace(m),
    frontFace: (m) => gl.frontFace(m),
    pixelStorei: (p, v) => gl.pixelStorei(p, v),
    finish: () => gl.finish(),
    readPixels: (x, y, w, h, format, type) => {
      const n = w * h * 4;
      const out = type === gl.FLOAT ? new Float32Array(n) : new Uint8Array(n);
      gl.readPixels(x, y, w, h, format, type, out);
      return base64(new Uint8Array(out.buffer));
    },
    createShader: (name, type) => void objects.set(name, gl.createShader(type)),
    shaderSource: (name, text) => gl.shaderSource(object(name), text),
    compileShader: (name) => gl.compileShader(object(name)),
    getShaderiv: (name, pname) => {
      const sh = object(name);
      if (pname === INFO_LOG_LENGTH) return logLength(gl.getShaderInfoLog(sh));
      return number(gl.getShaderParameter(sh, pname));
    },
    getShaderInfoLog: (name) => gl.getShaderInfoLog(object(name)) || '',
    createProgram: (name) => void objects.set(name, gl.createProgram()),
    attachShader: (p, s) => gl.attachShader(object(p), object(s)),
    linkProgram: (p) => gl.linkProgram(object(p)),
    getProgramiv: (name, pname) => {
      const p = object(name);
      if (pname === INFO_LOG_LENGTH) return logLength(gl.getProgramInfoLog(p));
      if (pname === ACTIVE_UNIFORM_MAX_LENGTH || pname === ACTIVE_ATTRIBUTE_MAX_LENGTH) return 256;
      return number(gl.getProgramParameter(p, pname));
    },
    getProgramInfoLog: (name) => gl.getProgramInfoLog(object(name)) || '',
    useProgram: (name) => gl.useProgram(object(name)),
    getActive: (name, index, attribute) => {
      const p = object(name);
      const info = attribute ? gl.getActiveAttrib(p, index) : gl.getActiveUniform(p, index);
      return info ? [info.name, info.size, info.type] : ['', 0, 0];
    },
    getUniformLocation: (p, text) => {
      const loc = gl.getUniformLocation(object(p), text);
      if (loc === null) return -1;
      locations.set(nextLocation, loc);
      return nextLocation++;
    },
    getAttribLocation: (p, text) => gl.getAttribLocation(object(p), text),
    uniformfv: (n, loc, data) => {
      const l = location(loc), v = floats(data);
      if (n === 1) gl.uniform1fv(l, v);
      else if (n === 2) gl.uniform2fv(l, v);
      else if (n === 3) gl.uniform3fv(l, v);
      else gl.uniform4fv(l, v);
    },
    uniform1iv: (loc, data) => gl.uniform1iv(location(loc), ints(data)),
    uniformMatrixfv: (n, loc, transpose, data) => {
      if (n === 3) gl.uniformMatrix3fv(location(loc), transpose, floats(data));
      else gl.uniformMatrix4fv(location(loc), transpose, floats(data));
    },
    bindBuffer: (target, name) => gl.bindBuffer(target, object(name)),
    bufferData: (target, size, data, usage) => {
      if (data === null) gl.bufferData(target, size, usage);
      else gl.bufferData(target, bytes(data), usage);
    },
    vertexAttribPointer: (i, size, type, normalized, stride, offset) =>
      gl.vertexAttribPointer(i, size, type, normalized, stride, offset),
    enableVertexAttribArray: (i) => gl.enableVertexAttribArray(i),
    disableVertexAttribArray: (i) => gl.disableVertexAttribArray(i),
    vertexAttrib4f: (i, x, y, z, w) => gl.vertexAttrib4f(i, x, y, z, w),
    bindFramebuffer: (target, name) => gl.bindFramebuffer(target, object(name)),
    framebufferRenderbuffer: (target, attachment, rbtarget, name) =>
      gl.framebufferRenderbuffer(target, attachment, rbtarget, object(name)),
    checkFramebufferStatus: (target) => gl.checkFramebufferStatus(target),
    bindRenderbuffer: (target, name) => gl.bindRenderbuffer(target, object(name)),
    renderbufferStorage: (target, format, w, h) => gl.renderbufferStorage(target, format, w, h),
    drawElements: (mode, count, type, offset) => gl.drawElements(mode, count, type, offset),
    drawArrays: (mode, first, count) => gl.drawArrays(mode, first, count),
    bindTexture: (target, name) => gl.bindTexture(target, object(name)),
    texImage2D: (target, level, internal, w, h, border, format, type, data) =>
      gl.texImage2D(target, level, internal, w, h, border, format, type, data === null ? null : bytes(data)),
    texParameteri: (target, pname, v) => gl.texParameteri(target, pname, v),
    activeTexture: (unit) => gl.activeTexture(unit),
    bindVertexArray: (name) => gl.bindVertexArray(object(name)),
    getActiveUniformsiv: (p, indices, pname) => Array.from(gl.getActiveUniforms(object(p), indices, pname), number),
    getActiveUniformBlockiv: (p, index, pname) => {
      const v = gl.getActiveUniformBlockParameter(object(p), index, pname);
      return v && typeof v === 'object' && 'length' in v ? Array.from(v, number) : [number(v)];
    },
    uniformBlockBinding: (p, index, binding) => gl.uniformBlockBinding(object(p), index, binding),
    bindBufferBase: (target, index, name) => gl.bindBufferBase(target, index, object(name)),
  };

  const run = (batch) => {
    let result = null;
    for (const call of batch) {
      const op = ops[call[0]];
      if (!op) throw new Error('unknown GL call ' + call[0]);
      result = op(...call.slice(1));
    }
    return result === undefined ? null : result;
  };
  Object.defineProperty(window, '__shadecheck_gl', {value: run});
  return {
    vendor: debug ? gl.getParameter(debug.UNMASKED_VENDOR_WEBGL) : gl.getParameter(gl.VENDOR),
    renderer: debug ? gl.getParameter(debug.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER),
    version: gl.getParameter(gl.VERSION),
    glsl: gl.getParameter(gl.SHADING_LANGUAGE_VERSION),
    floatTargets,
  };
})()
