// tpdm report of many rows (tpdm eval, tpdm batch): each metric against the
// MOS with its fitted psychometric curve (the paper's Fig. 6), then the table
// of rows, sorted by a click on a column's heading.
tpdm.run(() => {
  const D = tpdm.data();
  const { el, fmt } = tpdm;
  const page = document.getElementById("page");
  const rows = D.rows;
  const failed = rows.filter((r) => r.error).length;
  page.append(el("h1", { text: D.title }));
  page.append(el("p", { class: "files", id: "summary",
    text: `${rows.length} rows${failed ? `, ${failed} failed (their error in the table)` : ""}` }));

  // ---- scatters ---------------------------------------------------------------
  const palette = ["#3b4cc0", "#d1495b", "#2a9d8f", "#e9a23b", "#7b4fa0", "#6c757d", "#1b998b", "#c44536", "#4361ee", "#8ac926"];
  const models = [];
  if (D.model_column) for (const r of rows) if (!models.includes(String(r[D.model_column]))) models.push(String(r[D.model_column]));
  const colour = (r) => (D.model_column ? palette[models.indexOf(String(r[D.model_column])) % palette.length] : palette[0]);
  if (D.mos_column && D.scatters.length) {
    page.append(el("h2", { text: `Metrics against the ${D.mos_column.toUpperCase()}` }));
    if (models.length > 1) {
      const legend = el("div", { class: "legend" });
      models.forEach((m, i) => legend.append(el("span", {}, el("i", { style: `background:${palette[i % palette.length]}` }), m)));
      page.append(legend);
    }
    const box = el("div", { class: "scatters" });
    page.append(box);
    for (const s of D.scatters) {
      const pts = rows.filter((r) => typeof r[s.column] === "number" && typeof r[D.mos_column] === "number");
      const xs = pts.map((r) => r[s.column]).concat(s.curve.map((q) => q[0]));
      const ys = pts.map((r) => r[D.mos_column]);
      const x0 = Math.min(0, ...xs), x1 = Math.max(...xs, x0 + 1e-12);
      const y0 = Math.min(...ys), y1 = Math.max(...ys, y0 + 1e-12);
      const cell = el("figure", { "data-column": s.column });
      box.append(cell);
      const p = tpdm.plot(cell, { x: [x0, x1 + 0.04 * (x1 - x0)], y: [y0, y1], xlabel: s.label, ylabel: D.mos_column.toUpperCase(),
        id: `scatter-${s.column}` });
      for (const r of pts) {
        const c = tpdm.svg("circle", { class: "point", cx: p.sx(r[s.column]), cy: p.sy(r[D.mos_column]), r: 3.5,
          fill: colour(r), "data-line": r.line }, p.root);
        tpdm.svg("title", {}, c).textContent = `${r.distorted}: ${fmt(r[s.column])}, ${D.mos_column} ${fmt(r[D.mos_column])}`;
      }
      if (s.curve.length) tpdm.polyline(p.root, s.curve, "curve", p.sx, p.sy);
      const fit = s.fit ? `fitted \u03a6(${fmt(s.fit.a)} + ${fmt(s.fit.b)} x)` : "no fitted curve";
      cell.append(el("figcaption", { class: "note" },
        `${s.label}: PLCC ${fmt(s.plcc)}, SROCC ${fmt(s.srocc)}, ${pts.length} rows; ${fit}`));
    }
  }

  // ---- table ------------------------------------------------------------------
  page.append(el("h2", { text: "Rows" }));
  const numeric = D.columns.map((c) => rows.some((r) => typeof r[c] === "number"));
  const table = el("table", { class: "rows", id: "rows" });
  const head = el("tr", {});
  D.columns.forEach((c, i) => head.append(el("th", { class: numeric[i] ? "num" : "", "data-column": c, text: c })));
  table.append(el("thead", {}, head));
  const body = el("tbody", {});
  table.append(body);
  const trs = rows.map((r, index) => {
    const tr = el("tr", { class: r.error ? "failed" : "", "data-index": index, "data-line": r.line });
    D.columns.forEach((c, i) => {
      const v = Array.isArray(r[c]) ? r[c].join(" | ") : r[c];  // a row's warnings, as in CSV
      const td = el("td", { class: numeric[i] ? "num" : "", text: numeric[i] ? fmt(v) : v === null || v === undefined ? "" : String(v) });
      if (v !== null && v !== undefined) td.dataset.value = String(v);
      tr.append(td);
    });
    return tr;
  });
  trs.forEach((tr) => body.append(tr));
  page.append(el("div", { class: "table-wrap" }, table));

  // A click sorts by the column (again: the other way); empty cells go last.
  head.addEventListener("click", (e) => {
    const th = e.target.closest("th");
    if (!th) return;
    const i = [...head.children].indexOf(th), c = D.columns[i];
    const dir = th.getAttribute("aria-sort") === "ascending" ? -1 : 1;
    for (const h of head.children) h.removeAttribute("aria-sort");
    th.setAttribute("aria-sort", dir > 0 ? "ascending" : "descending");
    const order = rows.map((_, k) => k);
    order.sort((a, b) => {
      const x = rows[a][c], y = rows[b][c];
      const nx = x === null || x === undefined || x === "", ny = y === null || y === undefined || y === "";
      if (nx || ny) return nx === ny ? a - b : nx ? 1 : -1;
      const cmp = numeric[i] ? x - y : String(x).localeCompare(String(y), "en", { numeric: true });
      return cmp ? dir * cmp : a - b;
    });
    for (const k of order) body.append(trs[k]);
  });
});
