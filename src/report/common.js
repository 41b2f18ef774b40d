// tpdm reports: what the page of a pair and the page of a table share. The
// page writes its state into the DOM for scripts and tests: #status
// (data-state loading | ready | error) and #errors (one item per error).
"use strict";
const tpdm = (() => {
  const status = document.getElementById("status");
  const errors = document.getElementById("errors");

  function fail(message) {
    const li = document.createElement("li");
    li.textContent = message;
    errors.appendChild(li);
    status.dataset.state = "error";
    status.textContent = "error";
  }
  window.addEventListener("error", (e) => fail(`${e.message} (${e.filename || "page"}:${e.lineno || 0})`));
  window.addEventListener("unhandledrejection", (e) => fail(String(e.reason)));

  function ready() {
    if (status.dataset.state === "error") return;
    status.dataset.state = "ready";
    status.textContent = "ready";
  }

  const data = () => JSON.parse(document.getElementById("tpdm-data").textContent);

  // A binary array carried in base64 by <script type="application/octet-stream" id=...>.
  function array(id, Type) {
    const node = document.getElementById(id);
    if (!node) throw new Error(`the page lacks its array ${id}`);
    const text = atob(node.textContent.trim());
    const bytes = new Uint8Array(text.length);
    for (let i = 0; i < text.length; ++i) bytes[i] = text.charCodeAt(i);
    return new Type(bytes.buffer);
  }

  // Six significant digits; integers as they are; null / NaN as a dash.
  function fmt(x) {
    if (x === null || x === undefined || (typeof x === "number" && !Number.isFinite(x))) return "\u2014";
    if (typeof x !== "number") return String(x);
    if (Number.isInteger(x)) return String(x);
    const a = Math.abs(x);
    if (a !== 0 && (a < 1e-4 || a >= 1e7)) return x.toExponential(5).replace(/\.?0+e/, "e");
    return String(Number(x.toPrecision(6)));
  }

  function el(tag, attrs, ...children) {
    const node = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs || {})) {
      if (k === "class") node.className = v;
      else if (k === "text") node.textContent = v;
      else node.setAttribute(k, v);
    }
    for (const c of children) if (c !== null && c !== undefined) node.append(c);
    return node;
  }

  const SVG = "http://www.w3.org/2000/svg";
  function svg(tag, attrs, parent) {
    const node = document.createElementNS(SVG, tag);
    for (const [k, v] of Object.entries(attrs || {})) node.setAttribute(k, v);
    if (parent) parent.appendChild(node);
    return node;
  }

  // Round tick values over [lo, hi].
  function ticks(lo, hi, count) {
    if (!(hi > lo)) return [lo];
    const raw = (hi - lo) / count, p = Math.pow(10, Math.floor(Math.log10(raw)));
    const step = [1, 2, 5, 10].map((m) => m * p).find((s) => s >= raw) || raw;
    const out = [];
    for (let t = Math.ceil(lo / step) * step; t <= hi + step * 1e-9; t += step) out.push(Math.abs(t) < step * 1e-9 ? 0 : t);
    return out;
  }

  // Tick labels: large round numbers as 20k, 1.5M.
  function tickText(t) {
    const a = Math.abs(t);
    if (a >= 1e6 && a < 1e12) return `${Number((t / 1e6).toPrecision(4))}M`;
    if (a >= 1e4 && a < 1e6) return `${Number((t / 1e3).toPrecision(4))}k`;
    return fmt(Number(t.toPrecision(10)));
  }

  // A plot frame: axes with ticks and labels; returns the scales and the SVG.
  function plot(parent, { x, y, xlabel, ylabel, width = 420, height = 280, id }) {
    const m = { l: 52, r: 12, t: 10, b: 38 };
    const root = svg("svg", { class: "plot", viewBox: `0 0 ${width} ${height}`, role: "img" });
    if (id) root.id = id;
    parent.appendChild(root);
    const sx = (v) => m.l + ((v - x[0]) / (x[1] - x[0] || 1)) * (width - m.l - m.r);
    const sy = (v) => height - m.b - ((v - y[0]) / (y[1] - y[0] || 1)) * (height - m.t - m.b);
    for (const t of ticks(x[0], x[1], 5)) {
      svg("line", { class: "tick", x1: sx(t), x2: sx(t), y1: m.t, y2: height - m.b }, root);
      svg("text", { x: sx(t), y: height - m.b + 14, "text-anchor": "middle" }, root).textContent = tickText(t);
    }
    for (const t of ticks(y[0], y[1], 4)) {
      svg("line", { class: "tick", x1: m.l, x2: width - m.r, y1: sy(t), y2: sy(t) }, root);
      svg("text", { x: m.l - 5, y: sy(t) + 4, "text-anchor": "end" }, root).textContent = tickText(t);
    }
    svg("path", { class: "axis", d: `M${m.l},${m.t}V${height - m.b}H${width - m.r}` }, root);
    svg("text", { x: (m.l + width - m.r) / 2, y: height - 6, "text-anchor": "middle" }, root).textContent = xlabel;
    const yl = svg("text", { x: 0, y: 0, "text-anchor": "middle", transform: `translate(13 ${(m.t + height - m.b) / 2}) rotate(-90)` }, root);
    yl.textContent = ylabel;
    return { root, sx, sy };
  }

  function polyline(parent, points, cls, sx, sy) {
    const d = points.map(([a, b], i) => `${i ? "L" : "M"}${sx(a).toFixed(2)},${sy(b).toFixed(2)}`).join("");
    return svg("path", { class: cls, d }, parent);
  }

  // A guard: errors thrown while the page builds itself are reported in the DOM.
  function run(main) {
    try {
      const done = main();
      if (done !== false) ready();
    } catch (e) {
      fail(e && e.stack ? e.stack.split("\n")[0] : String(e));
    }
  }

  return { fail, ready, data, array, fmt, el, svg, plot, polyline, ticks, run };
})();
