// The Explore page: sliders and plots over the generated formulas (no kernel, no network).
// Every number shown comes from the generated modules wormsym.js (the catalogue, the input
// conditions) and wormsym_explore_data.js (the paper's placement bounds and the paper's
// parameters); this file only places the gait variables, lays out and draws.
//
// The first part (wormsymExploreCore: place, firstViolation, arcs) is pure and also runs
// under Node.js (module.exports), where tests/verbs/test_book.py compares it with
// wormsym.paper.second_problem.place and wormsym.design.half_period_arcs on random points.
(function (root) {
  "use strict";
  const GAIT = ["T1", "u1", "v1", "Tmin"];

  // --- the paper's placement of the gait variables (as wormsym.paper.second_problem.place
  //     with bounds_kind "paper"); W: the wormsym.js module, D: wormsymExplore ------------
  function place(W, D, r) {
    const p = {T: r.T, f_bw: r.f_bw, f_fw: r.rho * r.f_bw, f_u: r.eta * r.f_bw, L: r.L,
               T1: 0, u1: 0, v1: 0, Tmin: 0};
    p.T1 = r.T1r * D.evaluate("T1_hi_paper", p);
    const ulo = W.evaluate("u1_lo", p), uhi = W.evaluate("u1_hi", p);
    p.u1 = ulo + r.u_ratio * (uhi - ulo);
    const vlo = D.evaluate("v1_lo_paper", p), vhi = W.evaluate("v1_hi", p);
    p.v1 = vlo + r.v_ratio * (vhi - vlo);
    const tlo = W.evaluate("Tmin_lo", p), thi = W.evaluate("Tmin_hi", p);
    p.Tmin = tlo + r.Tminr * (thi - tlo);
    return p;
  }

  // --- the first violated condition at the placed point p, or null. The constants are
  //     checked before the placement's values: at T = 0 the placement divides by zero,
  //     and the violated condition is T > 0, not "v1 must be finite" -------------------
  function firstViolation(W, p) {
    const c = Object.assign({}, p, {T1: 1, u1: 1, v1: 1, Tmin: 1});
    const bad = W.violation(c);
    if (bad && !GAIT.includes(bad.variable)) return bad;
    return W.violation(p);
  }

  // --- the optimal force (as wormsym.design.half_period_arcs, kind "optimal",
  //     unattainable "nearest"): [start, end, F] on [0, T/2), or null where an arc has
  //     negative length; v: W.evaluateAll(p) -----------------------------------------
  function arcs(p, v) {
    const t2 = p.T1, t3 = p.T1 + v.T2, fbw = p.f_bw, fu = p.f_u;
    const lam = Math.min(Math.max(v.lambda_L, 0), 1);
    const pH = lam * (p.T1 - v.sigma_H), pI = (1 - lam) * (v.T3 - v.sigma_I);
    const a = [
      [0, pH, fbw], [pH, pH + v.sigma_H, fu], [pH + v.sigma_H, t2, fbw],
      [t2, t2 + v.tau1, fbw], [t2 + v.tau1, t2 + p.Tmin + v.tau2, fu],
      [t2 + p.Tmin + v.tau2, t3, fbw],
      [t3, t3 + pI, fbw], [t3 + pI, t3 + pI + v.sigma_I, fu], [t3 + pI + v.sigma_I, t3 + v.T3, fbw],
    ];
    // in floats pI + sigma_I can exceed T3 by a rounding (exactly T3 in Python's
    // fractions): a length within EPS of 0 is 0, a more negative one has no design
    const eps = 1e-12 * p.T;
    if (a.some(([s, e]) => e - s < -eps)) return null;
    return a.filter(([s, e]) => e - s > eps);
  }

  const core = {place, firstViolation, arcs};
  if (typeof module === "object" && module.exports) module.exports = core;
  root.wormsymExploreCore = core;
})(typeof globalThis !== "undefined" ? globalThis : this);

(function () {
  "use strict";
  if (typeof document === "undefined") return;  // under Node.js: the core only
  const W = window.wormsym;
  const D = window.wormsymExplore;
  const C = window.wormsymExploreCore;
  const root = document.getElementById("wormsym-explore");
  if (!root || !W || !D || !C) return;

  const CONTROLS = [
    ["T", "T (period)", 0.5, 30, 0.01],
    ["f_bw", "f_bw (backward friction)", 0.05, 5, 0.01],
    ["rho", "\u03c1 = f_fw / f_bw", 0.01, 0.99, 0.001],
    ["eta", "\u03b7 = f_u / f_bw", 1.01, 20, 0.01],
    ["L", "L (excursion limit)", 0.1, 80, 0.001],
    ["T1r", "T1r (T1 in its printed interval)", 0, 1, 0.001],
    ["Tminr", "Tminr (Tmin in its interval)", 0, 1, 0.001],
    ["u_ratio", "u_ratio (u1 in its interval)", 0, 1, 0.001],
    ["v_ratio", "v_ratio (v1 in its printed interval)", 0, 1, 0.001],
  ];
  const OUT = [
    ["T1", "T1 (placed)"], ["u1", "u1 (placed)"], ["v1", "v1 (placed)"], ["Tmin", "Tmin (placed)"],
    ["T2", "T2 (eqn_T2)"], ["T3", "T3 (eqn_T3)"], ["V", "V (eqn_V_final)"], ["X", "X"],
    ["E_min", "E_min"], ["E_max", "E_max"], ["L_attainable", "L in [E_min, E_max]"],
    ["P_u", "P_u (eqn_P_U)"], ["P_u_floor", "P_u floor f_fw / T"],
    ["P_u_over_floor", "P_u / floor"],
  ];
  const q = Object.assign({}, D.DEFAULTS);
  const el = (tag, attrs, text) => {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs || {})) e.setAttribute(k, v);
    if (text !== undefined) e.textContent = text;
    return e;
  };
  // ten significant digits (trailing zeros dropped); no gait or no number: a dash
  const fmt = (x) => (typeof x === "boolean" ? (x ? "yes" : "no")
    : Number.isFinite(x) ? String(Number(x.toPrecision(10))) : "\u2014");
  const short = (x) => String(Number(x.toPrecision(6)));
  const SVGNS = "http://www.w3.org/2000/svg";
  const svg = (tag, attrs) => {
    const e = document.createElementNS(SVGNS, tag);
    for (const [k, v] of Object.entries(attrs || {})) e.setAttribute(k, v);
    return e;
  };

  // --- the layout --------------------------------------------------------------------
  const controls = el("div", {class: "ws-controls"});
  for (const [key, label, lo, hi, step] of CONTROLS) {
    const row = el("div", {class: "ws-row"});
    row.appendChild(el("label", {for: "ws-range-" + key}, label));
    const r = el("input", {type: "range", id: "ws-range-" + key, min: lo, max: hi, step: step});
    const n = el("input", {type: "number", id: "ws-num-" + key, step: "any"});
    r.value = q[key];
    n.value = q[key];
    r.addEventListener("input", () => { q[key] = Number(r.value); n.value = r.value; update(); });
    n.addEventListener("change", () => {
      const x = Number(n.value);
      if (n.value.trim() === "" || !Number.isFinite(x)) { n.value = q[key]; return; }
      q[key] = x;
      r.value = x;
      update();
    });
    row.appendChild(r);
    row.appendChild(n);
    controls.appendChild(row);
  }
  root.appendChild(controls);
  const status = el("p", {id: "ws-status", class: "ws-status", role: "status"});
  root.appendChild(status);
  const table = el("table", {class: "ws-values"});
  const tbody = el("tbody");
  for (const [key, label] of OUT) {
    const tr = el("tr");
    tr.appendChild(el("th", {}, label));
    tr.appendChild(el("td", {id: "ws-out-" + key}));
    tbody.appendChild(tr);
  }
  table.appendChild(tbody);
  root.appendChild(table);
  root.appendChild(el("h3", {}, "The attainable excursion band [E_min, E_max] and L"));
  const band = svg("svg", {id: "ws-band", viewBox: "0 0 600 70", class: "ws-plot"});
  root.appendChild(band);
  root.appendChild(el("h3", {}, "The optimal force over one period"));
  const force = svg("svg", {id: "ws-force", viewBox: "0 0 600 260", class: "ws-plot"});
  root.appendChild(force);
  const forceNote = el("p", {id: "ws-force-note", class: "ws-note"});
  root.appendChild(forceNote);
  root.appendChild(el("h3", {}, "P_u over (T1r, Tminr)"));
  const mapBox = el("div", {class: "ws-map"});
  // the plot: 360 x 360 cells' area at (MX, MY), axes below and left, colour bar right
  const MX = 56, MY = 12, MS = 360;
  const canvas = el("canvas", {id: "ws-map", width: MX + MS + 110, height: MY + MS + 52,
                               "aria-label": "P_u over T1r (horizontal) and Tminr (vertical)"});
  mapBox.appendChild(canvas);
  root.appendChild(mapBox);
  const mapNote = el("p", {id: "ws-map-note", class: "ws-note"});
  root.appendChild(mapNote);

  const place = (r) => C.place(W, D, r);
  const arcs = C.arcs;

  // --- drawing -----------------------------------------------------------------------
  function clear(node) { while (node.firstChild) node.removeChild(node.firstChild); }
  function text(parent, x, y, s, attrs) {
    const t = svg("text", Object.assign({x, y, "font-size": 12}, attrs || {}));
    t.textContent = s;
    parent.appendChild(t);
  }
  function drawBand(v, L) {
    clear(band);
    if (!v) return;
    const lo = Math.min(v.E_min, L), hi = Math.max(v.E_max, L);
    const pad = 0.08 * (hi - lo || 1), x0 = lo - pad, x1 = hi + pad;
    const X = (e) => 20 + 560 * (e - x0) / (x1 - x0);
    band.appendChild(svg("line", {x1: 20, x2: 580, y1: 40, y2: 40, stroke: "#888"}));
    band.appendChild(svg("rect", {x: X(v.E_min), y: 28, width: Math.max(X(v.E_max) - X(v.E_min), 1),
                                   height: 24, fill: "#4c9be8", "fill-opacity": 0.5}));
    text(band, X(v.E_min), 22, "E_min " + v.E_min.toPrecision(4), {"text-anchor": "middle"});
    text(band, X(v.E_max), 66, "E_max " + v.E_max.toPrecision(4), {"text-anchor": "middle"});
    band.appendChild(svg("line", {id: "ws-band-L", x1: X(L), x2: X(L), y1: 14, y2: 58,
                                   stroke: "#d62728", "stroke-width": 3}));
    const right = X(L) > 440;  // keep the label inside the plot
    text(band, X(L) + (right ? -6 : 4), 14, "L = " + L.toPrecision(5),
         {fill: "#d62728", "text-anchor": right ? "end" : "start"});
  }
  function drawForce(p, a) {
    clear(force);
    force.removeAttribute("data-arcs");
    if (!a) return;
    force.setAttribute("data-arcs", JSON.stringify(a));
    const T = p.T, h = T / 2, fu = p.f_u;
    const X = (t) => 50 + 530 * t / T, Y = (f) => 130 - 110 * f / fu;
    force.appendChild(svg("line", {x1: 50, x2: 580, y1: Y(0), y2: Y(0), stroke: "#888"}));
    force.appendChild(svg("line", {x1: 50, x2: 50, y1: 15, y2: 245, stroke: "#888"}));
    let d = "";
    const pieces = a.map(([s, e, F]) => [s, e, F]).concat(a.map(([s, e, F]) => [s + h, e + h, -F]));
    for (const [s, e, F] of pieces) d += (d ? " L " : "M ") + X(s) + " " + Y(F) + " L " + X(e) + " " + Y(F);
    force.appendChild(svg("path", {d, fill: "none", stroke: "#111", "stroke-width": 2}));
    for (const f of [fu, p.f_bw, -p.f_bw, -fu]) {
      text(force, 46, Y(f) + 4, f.toPrecision(3), {"text-anchor": "end", "font-size": 10});
      force.appendChild(svg("line", {x1: 50, x2: 580, y1: Y(f), y2: Y(f), stroke: "#ddd"}));
    }
    for (const [t, s] of [[0, "0"], [h, "T/2"], [T, "T"], [p.T1 + p.Tmin, "t_dmin"],
                          [p.T1 + p.Tmin + h, "t_dmax"]]) {
      force.appendChild(svg("line", {x1: X(t), x2: X(t), y1: 15, y2: 245, stroke: "#c66",
                                     "stroke-dasharray": "3 3"}));
      text(force, X(t), 258, s, {"text-anchor": "middle", "font-size": 10});
    }
    text(force, 56, 14, "f(t)", {"font-size": 11});
  }
  const VIRIDIS = [[68, 1, 84], [72, 40, 120], [62, 74, 137], [49, 104, 142], [38, 130, 142],
                   [31, 158, 137], [53, 183, 121], [109, 205, 89], [180, 222, 44], [253, 231, 37]];
  function color(s) {
    const x = Math.min(Math.max(s, 0), 1) * (VIRIDIS.length - 1), i = Math.min(Math.floor(x), 8);
    const f = x - i, c0 = VIRIDIS[i], c1 = VIRIDIS[i + 1];
    return c0.map((c, k) => Math.round(c + f * (c1[k] - c)));
  }
  const N = 90;
  function drawMap(r) {
    const ctx = canvas.getContext("2d"), S = MS / N;
    const cells = [];
    let lo = Infinity, hi = -Infinity, nbad = 0;
    for (let i = 0; i < N; i++) {
      for (let j = 0; j < N; j++) {
        const p = place(Object.assign({}, r, {T1r: (i + 0.5) / N, Tminr: (j + 0.5) / N}));
        const bad = W.violation(p) !== null;
        const Pu = bad ? NaN : W.evaluate("P_u", p);
        const ok = !bad && W.evaluate("E_min", p) <= p.L && p.L <= W.evaluate("E_max", p);
        if (!bad && Number.isFinite(Pu)) { lo = Math.min(lo, Pu); hi = Math.max(hi, Pu); }
        if (bad) nbad++;
        cells.push([i, j, bad, Pu, ok]);
      }
    }
    const any = lo <= hi;  // at least one feasible cell with a finite P_u
    const X = (s) => MX + s * MS, Y = (s) => MY + (1 - s) * MS;  // s in [0, 1]
    ctx.fillStyle = "#fff";
    ctx.fillRect(0, 0, canvas.width, canvas.height);
    for (const [i, j, bad, Pu, ok] of cells) {
      if (bad || !Number.isFinite(Pu)) continue;
      const c = color((Pu - lo) / (hi - lo || 1));
      ctx.fillStyle = "rgba(" + c.join(",") + "," + (ok ? 1 : 0.45) + ")";
      ctx.fillRect(MX + i * S, MY + MS - (j + 1) * S, S, S);  // whole pixels: S = 4
    }
    ctx.save();
    ctx.beginPath();
    for (const [i, j, bad] of cells) if (bad) ctx.rect(MX + i * S, MY + MS - (j + 1) * S, S, S);
    ctx.clip();
    ctx.strokeStyle = "#555";
    ctx.lineWidth = 1;
    for (let k = -MS; k < MS; k += 8) {
      ctx.beginPath(); ctx.moveTo(MX + k, MY + MS); ctx.lineTo(MX + k + MS, MY); ctx.stroke();
    }
    ctx.restore();
    // axes: frame, ticks at 0, 0.25, ..., 1, labels
    ctx.strokeStyle = "#333"; ctx.lineWidth = 1; ctx.strokeRect(MX, MY, MS, MS);
    ctx.fillStyle = "#222"; ctx.font = "12px sans-serif";
    for (const s of [0, 0.25, 0.5, 0.75, 1]) {
      ctx.beginPath(); ctx.moveTo(X(s), MY + MS); ctx.lineTo(X(s), MY + MS + 5); ctx.stroke();
      ctx.beginPath(); ctx.moveTo(MX - 5, Y(s)); ctx.lineTo(MX, Y(s)); ctx.stroke();
      ctx.textAlign = "center"; ctx.textBaseline = "top"; ctx.fillText(String(s), X(s), MY + MS + 7);
      ctx.textAlign = "right"; ctx.textBaseline = "middle"; ctx.fillText(String(s), MX - 7, Y(s));
    }
    ctx.textAlign = "center"; ctx.textBaseline = "top";
    ctx.fillText("T1r (T1 in its printed interval)", MX + MS / 2, MY + MS + 26);
    ctx.save(); ctx.translate(14, MY + MS / 2); ctx.rotate(-Math.PI / 2);
    ctx.textBaseline = "middle"; ctx.fillText("Tminr (Tmin in its interval)", 0, 0); ctx.restore();
    // the colour bar: P_u from lo (bottom) to hi (top)
    const bx = MX + MS + 22, bw = 16;
    if (any) {
      for (let k = 0; k < MS; k++) {
        ctx.fillStyle = "rgb(" + color(1 - k / (MS - 1)).join(",") + ")";
        ctx.fillRect(bx, MY + k, bw, 1.5);
      }
      ctx.strokeRect(bx, MY, bw, MS);
      ctx.fillStyle = "#222"; ctx.textAlign = "left"; ctx.textBaseline = "middle";
      for (const s of [0, 0.5, 1]) {
        ctx.beginPath(); ctx.moveTo(bx + bw, Y(s)); ctx.lineTo(bx + bw + 4, Y(s)); ctx.stroke();
        ctx.fillText(short(lo + s * (hi - lo)), bx + bw + 6, Y(s));
      }
    }
    ctx.fillStyle = "#222"; ctx.textAlign = "left"; ctx.textBaseline = "top";
    ctx.fillText("P_u", bx, MY + MS + 7);
    const cx = X(r.T1r), cy = Y(r.Tminr);
    ctx.beginPath(); ctx.arc(cx, cy, 6, 0, 2 * Math.PI);
    ctx.fillStyle = "#fff"; ctx.fill(); ctx.strokeStyle = "#d62728"; ctx.lineWidth = 2; ctx.stroke();
    canvas.setAttribute("data-infeasible-cells", String(nbad));
    canvas.setAttribute("data-pu-range", any ? JSON.stringify([lo, hi]) : "");
    const hatch = "hatched: no feasible gait (STEP 4, " + nbad + " of " + N * N + " cells)";
    mapNote.textContent = (any
      ? "Colour: P_u from " + short(lo) + " (dark) to " + short(hi) + " (yellow); faded where L " +
        "is not attainable; " + hatch + "."
      : "No cell of the map is feasible at these constants: all " + N * N + " are hatched.") +
      " The red circle is the current point.";
  }

  let pending = false;
  function update() {
    if (pending) return;
    pending = true;
    window.requestAnimationFrame(() => { pending = false; render(); });
  }
  // the violated condition, said once: its label, and for a STEP 4 bound where the
  // variable lies and its feasible interval (six digits)
  function violationText(bad, p) {
    if (bad.lo === undefined) return "Violated: " + bad.label + ".";
    const x = short(p[bad.variable]);
    const iv = bad.lo > bad.hi ? "the interval is empty"
      : "feasible " + (bad.open ? "(" : "[") + short(bad.lo) + ", " + short(bad.hi) + (bad.open ? ")" : "]");
    return "Violated: " + bad.label + ": " + bad.variable + " = " + x + "; " + iv + ".";
  }
  function render() {
    const p = place(q);
    const bad = C.firstViolation(W, p);
    const v = bad ? null : W.evaluateAll(p);
    for (const [key] of OUT) {
      const td = document.getElementById("ws-out-" + key);
      const x = ["T1", "u1", "v1", "Tmin"].includes(key) ? p[key] : v ? v[key] : NaN;
      td.textContent = fmt(x);
    }
    status.className = "ws-status " + (bad ? "ws-bad" : "ws-ok");
    status.setAttribute("data-label", bad ? bad.label : "");
    status.textContent = bad ? violationText(bad, p)
      : "Feasible: every existence condition of STEP 4 holds." +
        (v.L_attainable ? "" : " L is outside [E_min, E_max]: E(T) = L cannot be met, " +
          "so P_u is the formula's value, not a realised gait.");
    drawBand(v, p.L);
    const a = v ? arcs(p, v) : null;
    drawForce(p, a);
    forceNote.textContent = !v ? "No gait, so no force." : !a
      ? "The bang-bang design has an arc of negative length here."
      : v.L_attainable ? "Bang-bang G on case 2; H and I with one f_u arc each, placed so that E(T) = L."
        : "L is not attainable: H and I of the nearest attainable excursion (as in Fig. 4).";
    drawMap(q);
    root.setAttribute("data-rendered", String(Number(root.getAttribute("data-rendered") || 0) + 1));
  }
  render();
})();
