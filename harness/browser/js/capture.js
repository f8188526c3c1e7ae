// shadecheck's capture of a WebGL page (harness/browser, docs/grading.md "Whole pages"), run in
// the page before any of its own scripts. It records what the page hands WebGL, not what its code
// says: at each draw call of the frame asked for, the program's shader sources, every active
// uniform's value as GL holds it (gl.getUniform), every active attribute's pointer or constant,
// the bytes of the buffers they read, and the state a draw depends on. Then it reads the canvas
// back, draws the same calls once more with the page's vertex shader and a constant fragment
// shader to learn which pixels a fragment covered, and hands all of it to the harness through the
// binding the harness names (fresh for every page), once. It forces preserveDrawingBuffer (the canvas is read after the
// frame) and antialias off (the reference judges one sample a pixel); the report says so.
//
// A page is not to be trusted: the binding's name and a token are fresh for every page, the
// binding is taken off the window before the page runs, and WebGL is queried through the
// functions as they were before the page's scripts could replace them.
(function () {
  'use strict';
  const FRAME = Number('SHADECHECK_FRAME');      // which frame to capture, 1 = the first
  const SETTLE_MS = Number('SHADECHECK_SETTLE_MS');  // after the load event: how long to wait for a frame
  const TOKEN = 'SHADECHECK_TOKEN';
  const done = window['SHADECHECK_BINDING'];
  try { delete window['SHADECHECK_BINDING']; } catch (e) { /* not configurable: the token still holds */ }
  if (typeof done !== 'function') return;
  const apply = Reflect.apply, stringify = JSON.stringify, encode = btoa, fromCharCode = String.fromCharCode;
  const later = setTimeout, addListener = EventTarget.prototype.addEventListener;
  const saved = new Map();  // prototype -> name -> the function before the page ran
  for (const C of [window.WebGLRenderingContext, window.WebGL2RenderingContext]) {
    if (!C) continue;
    const m = new Map();
    for (const k of Object.getOwnPropertyNames(C.prototype)) {
      const d = Object.getOwnPropertyDescriptor(C.prototype, k);
      if (d && typeof d.value === 'function') m.set(k, d.value);
    }
    saved.set(C.prototype, m);
  }
  let reported = false;
  const state = {
    asked: 0, created: 0, failed: 0, contextType: '', renderer: '', forced: [], frames: 0, drawsSeen: 0,
    draws: [], unsupported: []
  };
  const report = (msg) => {
    if (reported) return;
    reported = true;
    msg.asked = state.asked;
    msg.created = state.created;
    msg.failed = state.failed;
    msg.contextType = state.contextType;
    msg.forced = state.forced;
    msg.frames = state.frames;
    msg.drawsSeen = state.drawsSeen;
    msg.unsupported = state.unsupported;
    msg.token = TOKEN;
    if (!msg.renderer && state.renderer) msg.renderer = state.renderer;
    done(stringify(msg));
  };

  const b64 = (bytes) => {
    let s = '';
    for (let i = 0; i < bytes.length; i += 0x8000) s += apply(fromCharCode, null, bytes.subarray(i, i + 0x8000));
    return encode(s);
  };
  const bytesOf = (data) => {
    if (data instanceof ArrayBuffer) return new Uint8Array(data.slice(0));
    if (ArrayBuffer.isView(data)) return new Uint8Array(data.buffer.slice(data.byteOffset, data.byteOffset + data.byteLength));
    if (typeof data === 'number') return new Uint8Array(Math.max(0, data | 0));
    return new Uint8Array(0);
  };
  const numbers = (v) => {
    if (v === null || v === undefined) return [];
    if (typeof v === 'number' || typeof v === 'boolean') return [Number(v)];
    if (ArrayBuffer.isView(v) || Array.isArray(v)) return Array.from(v, Number);
    return [];
  };

  // Animation frames: a callback the page asks for first ends the frame a draw left open
  const frameEnders = [];
  const origRaf = window.requestAnimationFrame;
  window.requestAnimationFrame = function (cb) {
    return apply(origRaf, window, [function (t) {
      for (const end of frameEnders) end();
      if (typeof cb === 'function') return cb(t);
    }]);
  };

  const origGetContext = HTMLCanvasElement.prototype.getContext;
  HTMLCanvasElement.prototype.getContext = function (type, attrs) {
    const t = String(type);
    if (t !== 'webgl' && t !== 'experimental-webgl' && t !== 'webgl2') return origGetContext.apply(this, arguments);
    if (this.__shadecheckGl) return origGetContext.call(this, type, attrs);  // the same context, or null
    state.asked++;
    const a = Object.assign({}, attrs || {});
    if (a.preserveDrawingBuffer !== true) state.forced.push('preserveDrawingBuffer: true (the page asked for ' + (a.preserveDrawingBuffer === undefined ? 'the default, false' : String(a.preserveDrawingBuffer)) + ')');
    if (a.antialias !== false) state.forced.push('antialias: false (the page asked for ' + (a.antialias === undefined ? 'the default, true' : String(a.antialias)) + ')');
    a.preserveDrawingBuffer = true;
    a.antialias = false;
    const gl = origGetContext.call(this, type, a);
    if (!gl) { state.failed++; return gl; }
    state.created++;
    state.contextType = t === 'webgl2' ? 'webgl2' : 'webgl';
    this.__shadecheckGl = { type: t };
    instrument(gl, this, t === 'webgl2');
    try {  // named in every report, also of a page that goes on to throw
      const fns = saved.get(t === 'webgl2' ? window.WebGL2RenderingContext.prototype : window.WebGLRenderingContext.prototype);
      const dbg = apply(fns.get('getExtension'), gl, ['WEBGL_debug_renderer_info']);
      state.renderer = String(apply(fns.get('getParameter'), gl, [dbg ? dbg.UNMASKED_RENDERER_WEBGL : gl.RENDERER]));
    } catch (e) { /* left unnamed */ }
    return gl;
  };

  function instrument(gl, canvas, webgl2) {
    const fns = saved.get(webgl2 ? window.WebGL2RenderingContext.prototype : window.WebGLRenderingContext.prototype);
    // Every call the capture makes goes through the function the prototype had at the start
    const G = new Proxy({}, { get: (_, name) => (...args) => apply(fns.get(name), gl, args) });
    const ids = new WeakMap();
    const bytes = new Map();  // buffer id -> Uint8Array, as the page last gave it
    let nextId = 1;
    const idOf = (buf) => {
      if (!buf) return 0;
      if (!ids.has(buf)) ids.set(buf, nextId++);
      return ids.get(buf);
    };
    const bound = (target) =>
      G.getParameter(target === gl.ELEMENT_ARRAY_BUFFER ? gl.ELEMENT_ARRAY_BUFFER_BINDING : gl.ARRAY_BUFFER_BINDING);
    const orig = {};
    for (const name of ['bufferData', 'bufferSubData', 'drawArrays', 'drawElements', 'drawArraysInstanced',
                        'drawElementsInstanced', 'drawRangeElements']) {
      if (fns.has(name)) orig[name] = (...args) => apply(fns.get(name), gl, args);
    }
    gl.bufferData = function (target, data, usage, srcOffset, length) {
      const r = apply(orig.bufferData, null, arguments);
      let b = bytesOf(data);
      if (ArrayBuffer.isView(data) && srcOffset !== undefined) {
        const el = data.BYTES_PER_ELEMENT || 1;
        b = b.slice(srcOffset * el, length ? (srcOffset + length) * el : undefined);
      }
      if (target === gl.ARRAY_BUFFER || target === gl.ELEMENT_ARRAY_BUFFER) bytes.set(idOf(bound(target)), b);
      return r;
    };
    gl.bufferSubData = function (target, offset, data) {
      const r = apply(orig.bufferSubData, null, arguments);
      if (target === gl.ARRAY_BUFFER || target === gl.ELEMENT_ARRAY_BUFFER) {
        const id = idOf(bound(target));
        const old = bytes.get(id);
        const b = bytesOf(data);
        if (old && offset >= 0 && offset + b.length <= old.length) old.set(b, offset);
      }
      return r;
    };

    let frameOpen = false, generation = 0;
    const endFrame = (gen) => {
      if (!frameOpen || gen !== generation) return;  // that frame was ended already
      frameOpen = false;
      generation++;
      state.frames++;
      if (state.frames === FRAME) finish();
      else state.draws = [];
    };
    const snapshot = (draw) => {
      const prog = G.getParameter(gl.CURRENT_PROGRAM);
      const d = Object.assign({ uniforms: [], attributes: [], shaders: [] }, draw);
      if (!prog) { d.noProgram = true; return d; }
      for (const sh of G.getAttachedShaders(prog) || [])
        d.shaders.push({ type: G.getShaderParameter(sh, gl.SHADER_TYPE), source: G.getShaderSource(sh) || '' });
      const nu = G.getProgramParameter(prog, gl.ACTIVE_UNIFORMS);
      for (let i = 0; i < nu; i++) {
        const info = G.getActiveUniform(prog, i);
        if (!info) continue;
        const isArray = info.size > 1 || /\[0\]$/.test(info.name);
        const base = info.name.replace(/\[0\]$/, '');
        for (let k = 0; k < info.size; k++) {
          const name = isArray ? base + '[' + k + ']' : info.name;
          const loc = G.getUniformLocation(prog, name);
          if (!loc) continue;
          d.uniforms.push({ name: name, type: info.type, value: numbers(G.getUniform(prog, loc)) });
        }
      }
      const na = G.getProgramParameter(prog, gl.ACTIVE_ATTRIBUTES);
      for (let i = 0; i < na; i++) {
        const info = G.getActiveAttrib(prog, i);
        if (!info) continue;
        const loc = G.getAttribLocation(prog, info.name);
        const a = { name: info.name, type: info.type, location: loc };
        if (loc >= 0) {
          a.enabled = !!G.getVertexAttrib(loc, gl.VERTEX_ATTRIB_ARRAY_ENABLED);
          a.current = numbers(G.getVertexAttrib(loc, gl.CURRENT_VERTEX_ATTRIB));
          if (a.enabled) {
            a.buffer = idOf(G.getVertexAttrib(loc, gl.VERTEX_ATTRIB_ARRAY_BUFFER_BINDING));
            a.size = G.getVertexAttrib(loc, gl.VERTEX_ATTRIB_ARRAY_SIZE);
            a.componentType = G.getVertexAttrib(loc, gl.VERTEX_ATTRIB_ARRAY_TYPE);
            a.normalized = !!G.getVertexAttrib(loc, gl.VERTEX_ATTRIB_ARRAY_NORMALIZED);
            a.stride = G.getVertexAttrib(loc, gl.VERTEX_ATTRIB_ARRAY_STRIDE);
            a.offset = G.getVertexAttribOffset(loc, gl.VERTEX_ATTRIB_ARRAY_POINTER);
            if (webgl2) a.divisor = G.getVertexAttrib(loc, gl.VERTEX_ATTRIB_ARRAY_DIVISOR);
          }
        }
        d.attributes.push(a);
      }
      d.elementBuffer = idOf(G.getParameter(gl.ELEMENT_ARRAY_BUFFER_BINDING));
      d.framebuffer = !!G.getParameter(gl.FRAMEBUFFER_BINDING);
      d.viewport = numbers(G.getParameter(gl.VIEWPORT));
      d.clearColor = numbers(G.getParameter(gl.COLOR_CLEAR_VALUE));
      d.depthTest = G.isEnabled(gl.DEPTH_TEST);
      d.depthFunc = G.getParameter(gl.DEPTH_FUNC);
      d.cullFace = G.isEnabled(gl.CULL_FACE);
      d.cullMode = G.getParameter(gl.CULL_FACE_MODE);
      d.frontFace = G.getParameter(gl.FRONT_FACE);
      d.blend = G.isEnabled(gl.BLEND);
      d.scissor = G.isEnabled(gl.SCISSOR_TEST);
      d.colorMask = numbers(G.getParameter(gl.COLOR_WRITEMASK));
      d.program = prog;
      return d;
    };
    const drew = (draw) => {
      state.drawsSeen++;
      if (state.frames === FRAME - 1) state.draws.push(snapshot(draw));
      if (!frameOpen) {
        frameOpen = true;
        const gen = generation;
        later(() => endFrame(gen), 0);  // the frame ends when the task that drew it does...
      }
    };
    gl.drawArrays = function (mode, first, count) {
      drew({ kind: 'arrays', mode: mode, first: first, count: count });
      return orig.drawArrays(mode, first, count);
    };
    gl.drawElements = function (mode, count, type, offset) {
      drew({ kind: 'elements', mode: mode, count: count, indexType: type, offset: offset });
      return orig.drawElements(mode, count, type, offset);
    };
    for (const name of ['drawArraysInstanced', 'drawElementsInstanced', 'drawRangeElements']) {
      if (!orig[name]) continue;
      gl[name] = function () {
        if (state.unsupported.indexOf(name) < 0) state.unsupported.push(name);
        drew({ kind: name });
        return apply(orig[name], null, arguments);
      };
    }

    const coverageFragment = (vs) =>
      /^\s*#version\s+300\s+es/.test(vs)
        ? '#version 300 es\nprecision mediump float;\nout vec4 shadecheck_coverage;\nvoid main() { shadecheck_coverage = vec4(1.0); }\n'
        : 'precision mediump float;\nvoid main() { gl_FragColor = vec4(1.0); }\n';
    const setUniform = (loc, type, v) => {
      switch (type) {
        case gl.FLOAT: G.uniform1fv(loc, v); break;
        case gl.FLOAT_VEC2: G.uniform2fv(loc, v); break;
        case gl.FLOAT_VEC3: G.uniform3fv(loc, v); break;
        case gl.FLOAT_VEC4: G.uniform4fv(loc, v); break;
        case gl.INT_VEC2: case gl.BOOL_VEC2: G.uniform2iv(loc, v); break;
        case gl.INT_VEC3: case gl.BOOL_VEC3: G.uniform3iv(loc, v); break;
        case gl.INT_VEC4: case gl.BOOL_VEC4: G.uniform4iv(loc, v); break;
        case gl.FLOAT_MAT2: G.uniformMatrix2fv(loc, false, v); break;
        case gl.FLOAT_MAT3: G.uniformMatrix3fv(loc, false, v); break;
        case gl.FLOAT_MAT4: G.uniformMatrix4fv(loc, false, v); break;
        default: G.uniform1iv(loc, v.map(Math.round)); break;  // int, bool, samplers
      }
    };
    // The pixels a fragment of the frame's draws covers: the same draws, the page's vertex
    // shader, a constant fragment shader, into the cleared canvas
    const coverage = (w, h) => {
      while (G.getError() !== gl.NO_ERROR) { /* the page's own errors are not ours */ }
      if (webgl2) G.bindVertexArray(null);
      G.bindFramebuffer(gl.FRAMEBUFFER, null);
      G.disable(gl.BLEND);
      G.disable(gl.SCISSOR_TEST);
      G.colorMask(true, true, true, true);
      G.depthMask(true);
      G.clearColor(0, 0, 0, 0);
      G.clearDepth(1);
      G.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
      const programs = new Map();
      for (const d of state.draws) {
        if (d.noProgram || d.kind !== 'arrays' && d.kind !== 'elements') continue;
        let p = programs.get(d.program);
        if (!p) {
          const vsrc = (d.shaders.find((s) => s.type === gl.VERTEX_SHADER) || {}).source || '';
          const vs = G.createShader(gl.VERTEX_SHADER);
          G.shaderSource(vs, vsrc);
          G.compileShader(vs);
          const fs = G.createShader(gl.FRAGMENT_SHADER);
          G.shaderSource(fs, coverageFragment(vsrc));
          G.compileShader(fs);
          p = G.createProgram();
          G.attachShader(p, vs);
          G.attachShader(p, fs);
          for (const a of d.attributes) if (a.location >= 0) G.bindAttribLocation(p, a.location, a.name);
          G.linkProgram(p);
          if (!G.getProgramParameter(p, gl.LINK_STATUS)) return null;
          programs.set(d.program, p);
        }
        G.useProgram(p);
        for (const u of d.uniforms) {
          const loc = G.getUniformLocation(p, u.name);
          if (loc) setUniform(loc, u.type, u.value);
        }
        for (const a of d.attributes) {
          if (a.location < 0) continue;
          if (a.enabled) {
            G.bindBuffer(gl.ARRAY_BUFFER, buffers.get(a.buffer) || null);
            G.vertexAttribPointer(a.location, a.size, a.componentType, a.normalized, a.stride, a.offset);
            G.enableVertexAttribArray(a.location);
          } else {
            G.disableVertexAttribArray(a.location);
            G.vertexAttrib4fv(a.location, a.current.length === 4 ? a.current : [0, 0, 0, 1]);
          }
        }
        G.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, buffers.get(d.elementBuffer) || null);
        G.viewport(d.viewport[0], d.viewport[1], d.viewport[2], d.viewport[3]);
        if (d.depthTest) G.enable(gl.DEPTH_TEST); else G.disable(gl.DEPTH_TEST);
        G.depthFunc(d.depthFunc);
        if (d.cullFace) G.enable(gl.CULL_FACE); else G.disable(gl.CULL_FACE);
        G.cullFace(d.cullMode);
        G.frontFace(d.frontFace);
        if (d.kind === 'arrays') orig.drawArrays(d.mode, d.first, d.count);
        else orig.drawElements(d.mode, d.count, d.indexType, d.offset);
      }
      const px = new Uint8Array(w * h * 4);
      G.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, px);
      const cov = new Uint8Array(w * h);
      for (let i = 0; i < w * h; i++) cov[i] = px[4 * i] > 127 ? 1 : 0;
      return cov;
    };
    // ... or when the browser starts its next frame, whichever comes first
    frameEnders.push(() => { if (frameOpen) endFrame(generation); });

    // Buffer objects by id, for the coverage pass
    const buffers = new Map();
    gl.bindBuffer = function (target, buf) {
      if (buf) buffers.set(idOf(buf), buf);
      return G.bindBuffer(target, buf);
    };

    function finish() {
      try {
        const w = gl.drawingBufferWidth, h = gl.drawingBufferHeight;
        G.bindFramebuffer(gl.FRAMEBUFFER, null);
        const px = new Uint8Array(w * h * 4);
        G.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, px);
        const used = new Set();
        for (const d of state.draws) {
          if (d.elementBuffer) used.add(d.elementBuffer);
          for (const a of d.attributes) if (a.enabled && a.buffer) used.add(a.buffer);
        }
        const out = {};
        for (const id of used) out[id] = b64(bytes.get(id) || new Uint8Array(0));
        let renderer = String(G.getParameter(gl.RENDERER));
        const dbg = G.getExtension('WEBGL_debug_renderer_info');
        if (dbg) renderer = String(G.getParameter(dbg.UNMASKED_RENDERER_WEBGL));
        const draws = state.draws.map((d) => { const c = Object.assign({}, d); delete c.program; return c; });
        const cov = coverage(w, h);
        report({
          status: 'drawn', width: w, height: h, canvasWidth: canvas.width, canvasHeight: canvas.height,
          renderer: renderer, version: String(G.getParameter(gl.VERSION)), draws: draws, buffers: out,
          pixels: b64(px), coverage: cov ? b64(cov) : null
        });
      } catch (e) {
        report({ status: 'capture-error', message: String(e && e.stack || e) });
      }
    }
  }

  apply(addListener, window, ['load', () => {
    later(() => {
      if (reported) return;
      if (state.asked === 0) report({ status: 'no-webgl', message: 'the page never asked a canvas for a WebGL context' });
      else if (state.created === 0) report({ status: 'no-webgl', message: 'the browser gave the page no WebGL context' });
      else if (state.drawsSeen === 0) report({ status: 'nothing-drawn', message: 'the page made a WebGL context but drew nothing' });
      else report({ status: 'too-few-frames', message: 'the page drew ' + state.frames + ' frame(s); frame ' + FRAME + ' was asked for' });
    }, SETTLE_MS);
  }]);
})();
