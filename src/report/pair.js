// tpdm report of one comparison: both meshes in WebGL with one camera (orbit,
// zoom, pan), the reference coloured by its map (on or off, range slider,
// colour bar), the numbers of `tpdm compare --json`, the histogram of LTPDM
// and the psychometric curve of eq. 7 with this pair's point on it.
// After the first frame, #pixels holds what each canvas shows (the share of
// pixels that are not background, the number of distinct colours).
tpdm.run(() => {
  const D = tpdm.data();
  const R = D.result;
  const { el, fmt } = tpdm;
  const page = document.getElementById("page");

  // ---- heading, views, controls ---------------------------------------------
  page.append(el("h1", { text: D.title }));
  page.append(el("p", { class: "files" }, `reference ${R.reference.file} \u00b7 distorted ${R.distorted.file}`));
  const views = el("section", { class: "views" });
  const canvases = {};
  for (const [side, caption] of [["reference", `reference, coloured by ${D.value_name}`], ["distorted", "distorted"]]) {
    const canvas = el("canvas", { id: `view-${side}`, "aria-label": caption });
    canvases[side] = canvas;
    views.append(el("div", { class: "view" }, canvas, el("span", { class: "caption", text: caption })));
  }
  page.append(views);

  const mapToggle = el("input", { type: "checkbox", id: "map-toggle", checked: "" });
  const lo = el("input", { type: "range", id: "range-lo", min: 0, max: 1000, value: 0 });
  const hi = el("input", { type: "range", id: "range-hi", min: 0, max: 1000, value: 1000 });
  const loText = el("span", { id: "range-lo-value" }), hiText = el("span", { id: "range-hi-value" });
  const bar = el("canvas", { id: "colour-bar", width: 256, height: 1 });
  const reset = el("button", { id: "reset-view", type: "button", text: "reset view" });
  page.append(el("div", { class: "controls" },
    el("label", {}, mapToggle, ` map (${D.value_name})`),
    el("span", { class: "colourbar" }, loText, bar, hiText),
    el("span", { class: "range" }, "range ", lo, " ", hi),
    reset,
    el("span", { class: "note", text: "drag: orbit \u00b7 shift- or right-drag: pan \u00b7 wheel: zoom \u00b7 double-click: reset" })));
  const n = (x) => x.toLocaleString("en");
  const shown = ["reference", "distorted"].filter((side) => D.meshes[side].simplified)
    .map((side) => `the ${side} mesh with ${n(D.meshes[side].shown_triangles)} of its ${n(D.meshes[side].triangles)} triangles`);
  if (shown.length)
    page.append(el("p", { class: "note", id: "display-note",
      text: `Simplified for display only (above ${n(D.display_triangles)} triangles): ${shown.join(", ")}. ` +
        "Every number, the histogram and the range come from the whole meshes." }));

  // ---- numbers ----------------------------------------------------------------
  const grid = el("section", { class: "grid" });
  page.append(grid);
  const rows = [];
  const add = (label, field, value, note) => { if (value !== undefined) rows.push([label, field, value, note || ""]); };
  const pct = R.options ? R.options.local_percentile : 95;
  add("TPDM", "tpdm", R.tpdm, "eq. 6: 0 = no visible difference");
  add("score", "score", R.score, "eq. 7: psychometric scale");
  add(`LTPDM p${pct}`, "ltpdm_p95", R.ltpdm_p95);
  add("LTPDM max", "ltpdm_max", R.ltpdm_max);
  const st = R.statistics && R.statistics.ltpdm;
  if (st) { add("LTPDM mean", "statistics.ltpdm.mean", st.mean); add("LTPDM std", "statistics.ltpdm.std", st.std); }
  const d = R.distances;
  if (d) {
    add("Hausdorff", "distances.hausdorff", d.hausdorff, "symmetric");
    add("Hausdorff / diagonal", "distances.hausdorff_relative", d.hausdorff_relative);
    add("RMS", "distances.rms", d.rms);
    add("MRMS", "distances.mrms", d.mrms, "max of the one-sided RMS");
    add("MRMS / diagonal", "distances.mrms_relative", d.mrms_relative);
  }
  add("reference vertices", "reference.vertices", R.reference.vertices);
  add("reference triangles", "reference.faces", R.reference.faces);
  add("distorted vertices", "distorted.vertices", R.distorted.vertices);
  add("distorted triangles", "distorted.faces", R.distorted.faces);
  add("radius", "radius", R.radius, "eq. 1's ball");
  add("epsilon", "epsilon", R.epsilon, "eq. 3 and 5");
  add("vertices per ball", "mean_ball_vertices", R.mean_ball_vertices);
  add("misprojected vertices", "misprojected_vertices", R.misprojected_vertices);
  for (const [k, v] of Object.entries(R.stages || {})) add(`${k.replace(/_/g, " ")} (s)`, `stages.${k}`, v);
  add("seconds", "seconds", R.seconds, "the whole pair, reading included");
  add("threads", "threads", R.threads);
  add("version", "version", R.version);
  const table = el("table", { class: "numbers", id: "numbers" });
  for (const [label, field, value, note] of rows)
    table.append(el("tr", { "data-field": field, "data-value": String(value) },
      el("th", { text: label }), el("td", { class: "num", text: fmt(value) }), el("td", { class: "note", text: note })));
  const warnings = el("ul", { class: "warnings", id: "warnings" });
  for (const w of R.warnings || []) warnings.append(el("li", { text: w }));
  grid.append(el("div", {}, el("h2", { text: "Numbers" }), table,
    (R.warnings || []).length ? el("h2", { text: "Warnings" }) : null, warnings));

  // ---- histogram and psychometric curve ---------------------------------------
  const plots = el("div", {});
  grid.append(plots);
  if (st && st.histogram) {
    const h = st.histogram, top = Math.max(...h.counts, 1);
    plots.append(el("h2", { text: "Histogram of LTPDM" }));
    const p = tpdm.plot(plots, { x: [h.edges[0], h.edges[h.edges.length - 1]], y: [0, top], xlabel: "LTPDM",
      ylabel: "vertices", id: "histogram" });
    h.counts.forEach((c, i) => tpdm.svg("rect", { class: "bar", x: p.sx(h.edges[i]), y: p.sy(c),
      width: Math.max(0.5, p.sx(h.edges[i + 1]) - p.sx(h.edges[i]) - 0.5), height: p.sy(0) - p.sy(c),
      "data-count": c }, p.root));
  }
  const curves = el("div", {});
  grid.append(curves);
  if (D.curve && R.tpdm !== undefined) {
    const c = D.curve, xs = c.points.map((q) => q[0]);
    curves.append(el("h2", { text: "Psychometric curve (eq. 7)" }));
    const p = tpdm.plot(curves, { x: [xs[0], xs[xs.length - 1]], y: [0, 1], xlabel: "TPDM",
      ylabel: `score = \u03a6(${c.a} + ${c.b} TPDM)`, id: "psychometric" });
    tpdm.polyline(p.root, c.points, "curve", p.sx, p.sy);
    tpdm.svg("circle", { class: "marker", id: "pair-point", cx: p.sx(R.tpdm), cy: p.sy(R.score), r: 5,
      "data-x": String(R.tpdm), "data-y": String(R.score) }, p.root);
  }

  // ---- WebGL ------------------------------------------------------------------
  const colours = new Uint8Array(256 * 4);
  for (let i = 0; i < 256; ++i) {
    for (let k = 0; k < 3; ++k) colours[4 * i + k] = D.colours[3 * i + k];
    colours[4 * i + 3] = 255;
  }
  {
    const ctx = bar.getContext("2d"), img = ctx.createImageData(256, 1);
    img.data.set(colours);
    ctx.putImageData(img, 0, 0);
  }

  const VS = `attribute vec3 position; attribute vec3 normal; attribute float value;
uniform mat4 modelView, projection; varying vec3 vNormal, vPos; varying float vValue;
void main() { vec4 p = modelView * vec4(position, 1.0); vPos = p.xyz; vNormal = mat3(modelView) * normal;
  vValue = value; gl_Position = projection * p; }`;
  const FS = `precision highp float; uniform sampler2D ramp; uniform float lo, hi, useMap;
varying vec3 vNormal, vPos; varying float vValue;
void main() { vec3 n = normalize(vNormal); float light = abs(dot(n, normalize(-vPos)));
  float t = clamp((vValue - lo) / max(hi - lo, 1e-30), 0.0, 1.0);
  vec3 base = useMap > 0.5 ? texture2D(ramp, vec2((t * 255.0 + 0.5) / 256.0, 0.5)).rgb : vec3(0.74);
  gl_FragColor = vec4(base * (0.3 + 0.7 * light), 1.0); }`;
  const BACKGROUND = [245 / 255, 246 / 255, 248 / 255];

  function normalsOf(pos, idx) {
    const n = new Float32Array(pos.length);
    for (let f = 0; f < idx.length; f += 3) {
      const a = 3 * idx[f], b = 3 * idx[f + 1], c = 3 * idx[f + 2];
      const ux = pos[b] - pos[a], uy = pos[b + 1] - pos[a + 1], uz = pos[b + 2] - pos[a + 2];
      const vx = pos[c] - pos[a], vy = pos[c + 1] - pos[a + 1], vz = pos[c + 2] - pos[a + 2];
      const nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
      for (const v of [a, b, c]) { n[v] += nx; n[v + 1] += ny; n[v + 2] += nz; }
    }
    return n;
  }

  function viewer(canvas, side) {
    const opts = { antialias: true, preserveDrawingBuffer: true };
    let gl = canvas.getContext("webgl2", opts);
    if (!gl) {
      gl = canvas.getContext("webgl", opts);
      if (gl && !gl.getExtension("OES_element_index_uint")) gl = null;
    }
    if (!gl) throw new Error("WebGL is not available in this browser: the 3D views cannot be drawn");
    const compile = (type, src) => {
      const s = gl.createShader(type);
      gl.shaderSource(s, src);
      gl.compileShader(s);
      if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) throw new Error(gl.getShaderInfoLog(s));
      return s;
    };
    const prog = gl.createProgram();
    gl.attachShader(prog, compile(gl.VERTEX_SHADER, VS));
    gl.attachShader(prog, compile(gl.FRAGMENT_SHADER, FS));
    gl.linkProgram(prog);
    if (!gl.getProgramParameter(prog, gl.LINK_STATUS)) throw new Error(gl.getProgramInfoLog(prog));
    gl.useProgram(prog);
    const m = D.meshes[side];
    const pos = tpdm.array(m.positions, Float32Array), idx = tpdm.array(m.indices, Uint32Array);
    const values = m.values ? tpdm.array(m.values, Float32Array) : new Float32Array(pos.length / 3);
    const attribute = (name, data, size) => {
      const loc = gl.getAttribLocation(prog, name);
      if (loc < 0) return;
      gl.bindBuffer(gl.ARRAY_BUFFER, gl.createBuffer());
      gl.bufferData(gl.ARRAY_BUFFER, data, gl.STATIC_DRAW);
      gl.enableVertexAttribArray(loc);
      gl.vertexAttribPointer(loc, size, gl.FLOAT, false, 0, 0);
    };
    attribute("position", pos, 3);
    attribute("normal", normalsOf(pos, idx), 3);
    attribute("value", values, 1);
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, gl.createBuffer());
    gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, idx, gl.STATIC_DRAW);
    gl.bindTexture(gl.TEXTURE_2D, gl.createTexture());
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA, 256, 1, 0, gl.RGBA, gl.UNSIGNED_BYTE, colours);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, gl.CLAMP_TO_EDGE);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, gl.CLAMP_TO_EDGE);
    const u = (name) => gl.getUniformLocation(prog, name);
    const loc = { mv: u("modelView"), pr: u("projection"), lo: u("lo"), hi: u("hi"), map: u("useMap"), ramp: u("ramp") };
    gl.enable(gl.DEPTH_TEST);
    return {
      draw(cam, state) {
        const dpr = window.devicePixelRatio || 1;
        const w = Math.max(1, Math.round(canvas.clientWidth * dpr)), h = Math.max(1, Math.round(canvas.clientHeight * dpr));
        if (canvas.width !== w || canvas.height !== h) { canvas.width = w; canvas.height = h; }
        gl.viewport(0, 0, w, h);
        gl.clearColor(...BACKGROUND, 1);
        gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
        gl.uniformMatrix4fv(loc.mv, false, cam.modelView());
        gl.uniformMatrix4fv(loc.pr, false, cam.projection(w / h));
        gl.uniform1f(loc.lo, state.lo);
        gl.uniform1f(loc.hi, state.hi);
        gl.uniform1f(loc.map, side === "reference" && state.map ? 1 : 0);
        gl.uniform1i(loc.ramp, 0);
        gl.drawElements(gl.TRIANGLES, idx.length, gl.UNSIGNED_INT, 0);
      },
      // Share of pixels that are not the background, and distinct colours.
      pixels() {
        const w = canvas.width, h = canvas.height, px = new Uint8Array(4 * w * h);
        gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, px);
        const bg = BACKGROUND.map((c) => Math.round(c * 255));
        let fg = 0;
        const seen = new Set();
        for (let i = 0; i < px.length; i += 4) {
          if (Math.abs(px[i] - bg[0]) + Math.abs(px[i + 1] - bg[1]) + Math.abs(px[i + 2] - bg[2]) > 3) ++fg;
          if (seen.size < 100000) seen.add((px[i] << 16) | (px[i + 1] << 8) | px[i + 2]);
        }
        return { foreground: fg / (w * h), colours: seen.size };
      },
    };
  }

  // One camera for both views: orbit about a target, at a distance.
  const FOV = (30 * Math.PI) / 180;
  const camera = {
    reset() { this.yaw = 0; this.pitch = 0; this.target = [0, 0, 0]; this.zoom = 1; },
    rotation() {
      const cy = Math.cos(this.yaw), sy = Math.sin(this.yaw), cp = Math.cos(this.pitch), sp = Math.sin(this.pitch);
      // rows of R = Rx(pitch) Ry(yaw)
      return [[cy, 0, sy], [sp * sy, cp, -sp * cy], [-cp * sy, sp, cp * cy]];
    },
    distance() { return (0.5 / Math.sin(FOV / 2)) * this.zoom; },
    modelView() {
      const r = this.rotation(), t = this.target, dist = this.distance();
      const m = new Float32Array(16);
      for (let i = 0; i < 3; ++i) {
        for (let j = 0; j < 3; ++j) m[4 * j + i] = r[i][j];
        m[12 + i] = -(r[i][0] * t[0] + r[i][1] * t[1] + r[i][2] * t[2]);
      }
      m[14] -= dist;
      m[15] = 1;
      return m;
    },
    projection(aspect) {
      const fovy = aspect >= 1 ? FOV : 2 * Math.atan(Math.tan(FOV / 2) / aspect);
      const f = 1 / Math.tan(fovy / 2), dist = this.distance(), near = Math.max(dist * 0.01, dist - 2), far = dist + 2;
      const m = new Float32Array(16);
      m[0] = f / aspect; m[5] = f; m[10] = (far + near) / (near - far); m[11] = -1; m[14] = (2 * far * near) / (near - far);
      return m;
    },
  };
  camera.reset();

  const r0 = D.range;
  const state = { map: true, lo: r0.lo, hi: r0.hi };
  const span = r0.max - r0.min || 1;
  const toValue = (slider) => r0.min + (span * Number(slider.value)) / 1000;
  lo.value = String(Math.round((1000 * (r0.lo - r0.min)) / span));
  hi.value = String(Math.round((1000 * (r0.hi - r0.min)) / span));
  const showRange = () => { loText.textContent = fmt(state.lo); hiText.textContent = fmt(state.hi); };
  showRange();

  const viewers = [viewer(canvases.reference, "reference"), viewer(canvases.distorted, "distorted")];
  let pending = false;
  const draw = () => {
    if (pending) return;
    pending = true;
    requestAnimationFrame(() => { pending = false; for (const v of viewers) v.draw(camera, state); });
  };

  mapToggle.addEventListener("change", () => { state.map = mapToggle.checked; draw(); });
  const onRange = () => {
    let a = toValue(lo), b = toValue(hi);
    if (b <= a) b = a + span / 1000;
    state.lo = a; state.hi = b;
    showRange();
    draw();
  };
  lo.addEventListener("input", onRange);
  hi.addEventListener("input", onRange);
  reset.addEventListener("click", () => { camera.reset(); draw(); });

  for (const canvas of Object.values(canvases)) {
    let drag = null;
    canvas.addEventListener("contextmenu", (e) => e.preventDefault());
    canvas.addEventListener("pointerdown", (e) => {
      canvas.setPointerCapture(e.pointerId);
      drag = { x: e.clientX, y: e.clientY, pan: e.shiftKey || e.button === 2 || e.button === 1 };
    });
    canvas.addEventListener("pointermove", (e) => {
      if (!drag) return;
      const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
      drag.x = e.clientX; drag.y = e.clientY;
      if (drag.pan) {
        const r = camera.rotation(), s = (camera.distance() * Math.tan(FOV / 2) * 2) / canvas.clientHeight;
        for (let k = 0; k < 3; ++k) camera.target[k] += s * (-dx * r[0][k] + dy * r[1][k]);
      } else {
        camera.yaw += dx * 0.01;
        camera.pitch = Math.max(-1.55, Math.min(1.55, camera.pitch + dy * 0.01));
      }
      draw();
    });
    canvas.addEventListener("pointerup", () => { drag = null; });
    canvas.addEventListener("wheel", (e) => {
      e.preventDefault();
      camera.zoom = Math.max(0.05, Math.min(20, camera.zoom * Math.exp(e.deltaY * 0.001)));
      draw();
    }, { passive: false });
    canvas.addEventListener("dblclick", () => { camera.reset(); draw(); });
  }
  window.addEventListener("resize", draw);

  // The first frame, then what it shows, then ready.
  requestAnimationFrame(() => {
    try {
      for (const v of viewers) v.draw(camera, state);
      const [a, b] = viewers.map((v) => v.pixels());
      const px = el("div", { id: "pixels", hidden: "",
        "data-reference-foreground": a.foreground.toFixed(4), "data-reference-colours": a.colours,
        "data-distorted-foreground": b.foreground.toFixed(4), "data-distorted-colours": b.colours });
      document.body.append(px);
      tpdm.ready();
    } catch (e) {
      tpdm.fail(String(e && e.message ? e.message : e));
    }
  });
  return false;  // ready after the first frame
});
