/* thermalsoar flight viewer: draws the flights embedded in #view-data with plotly.
 *
 * Written into every page by thermalsoar.training.view_page. The page carries plotly's
 * offline bundle gzipped in #plotly-gz (a third of its size) and unpacks it here, so it
 * needs no network. One slider time t (seconds from each flight's own start, so that
 * several flights line up) drives a marker per flight, the thermal's core line and its
 * ring at the glider's height (in a field: every living thermal) and a line across the
 * time plots. window.thermalsoarView exposes the state for tests.
 */
(function () {
  "use strict";
  const DATA = JSON.parse(document.getElementById("view-data").textContent);
  const PALETTE = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf", "#8c564b", "#e377c2"];
  const RING_POINTS = 37;
  const statusEl = document.getElementById("status");
  const slider = document.getElementById("time");
  const clock = document.getElementById("clock");
  const readout = document.getElementById("readout");
  const view = { ready: false, t: 0, sources: [], counts: {} };
  window.thermalsoarView = view;

  async function loadPlotly() {
    if (window.Plotly) return;
    if (typeof DecompressionStream === "undefined") {
      throw new Error("this browser cannot unpack the page's plotly bundle (no DecompressionStream)");
    }
    const text = atob(document.getElementById("plotly-gz").textContent.trim());
    const bytes = new Uint8Array(text.length);
    for (let i = 0; i < text.length; i++) bytes[i] = text.charCodeAt(i);
    const stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream("gzip"));
    // as a script file of its own (a blob: URL, no network): the browser compiles it off the
    // main thread, where an inline script's text would be parsed on it
    const code = await new Response(stream, { headers: { "Content-Type": "text/javascript" } }).blob();
    const url = URL.createObjectURL(code);
    try {
      await new Promise((resolve, reject) => {
        const script = document.createElement("script");
        script.onload = resolve;
        script.onerror = () => reject(new Error("the page's plotly bundle did not load"));
        script.src = url;
        document.head.appendChild(script);
      });
    } finally {
      URL.revokeObjectURL(url);
    }
  }

  function indexAt(src, t) {  // the last sample at or before t (the first before the start)
    const tr = src.rel;
    let lo = 0, hi = tr.length - 1;
    if (t >= tr[hi]) return hi;
    while (lo < hi) {
      const mid = (lo + hi + 1) >> 1;
      if (tr[mid] <= t) lo = mid; else hi = mid - 1;
    }
    return lo;
  }

  const minOf = (a) => a.reduce((m, v) => (v < m ? v : m), Infinity);
  const maxOf = (a) => a.reduce((m, v) => (v > m ? v : m), -Infinity);
  const deg = (v) => (v === null || v === undefined ? null : v * 180 / Math.PI);
  const esc = (text) => String(text).replace(/[&<>"']/g, (c) => `&#${c.charCodeAt(0)};`);
  const fmt = (v, digits, unit) => (v === null || v === undefined ? "-" : v.toFixed(digits) + unit);

  function prepare() {
    let top = 1, spanE = [Infinity, -Infinity], spanN = [Infinity, -Infinity];
    DATA.sources.forEach((s, k) => {
      s.color = PALETTE[k % PALETTE.length];
      s.rel = s.time_s.map((t) => t - s.time_s[0]);
      top = Math.max(top, maxOf(s.height_m));
      spanE = [Math.min(spanE[0], minOf(s.east_m)), Math.max(spanE[1], maxOf(s.east_m))];
      spanN = [Math.min(spanN[0], minOf(s.north_m)), Math.max(spanN[1], maxOf(s.north_m))];
      if (s.field) {  // the rows of each snapshot time, in order
        s.snapshots = [];
        s.field.time_s.forEach((t, j) => {
          const last = s.snapshots[s.snapshots.length - 1];
          if (last && last.t === t) last.stop = j + 1; else s.snapshots.push({ t: t - s.time_s[0], start: j, stop: j + 1 });
        });
      }
    });
    view.top = top * 1.15;
    view.tMax = Math.max(...DATA.sources.map((s) => s.rel[s.rel.length - 1]));
    view.span = { e: spanE, n: spanN };
  }

  function coreAt(s, i) {  // core line from the ground to the top and the ring at the glider's height
    const c = s.core, cn = c.centre_north_m[i], ce = c.centre_east_m[i], h = s.height_m[i], r = c.radius_m[i];
    const line = { x: [ce, ce], y: [cn - s.lean_m_per_m * h, cn + s.lean_m_per_m * (view.top - h)], z: [0, view.top] };
    const ring = { x: [], y: [], z: [] };
    if (r !== null) {
      for (let j = 0; j < RING_POINTS; j++) {
        const a = 2 * Math.PI * j / (RING_POINTS - 1);
        ring.x.push(ce + r * Math.sin(a)); ring.y.push(cn + r * Math.cos(a)); ring.z.push(h);
      }
    }
    return { line, ring };
  }

  function fieldAt(s, t, hGlider) {  // every living thermal of the last snapshot: lines and marks
    const f = s.field, lines = { x: [], y: [], z: [] }, marks = { x: [], y: [], z: [], w: [] };
    let snap = s.snapshots[0];
    for (const sn of s.snapshots) { if (sn.t <= t) snap = sn; else break; }
    for (let j = snap.start; j < snap.stop; j++) {
      const n = f.north_m[j], e = f.east_m[j], h = f.height_m[j], lean = f.lean_m_per_m[j];
      lines.x.push(e, e, null); lines.y.push(n - lean * h, n + lean * (view.top - h), null); lines.z.push(0, view.top, null);
      marks.x.push(e); marks.y.push(n + lean * (hGlider - h)); marks.z.push(hGlider); marks.w.push(f.core_updraft_mps[j]);
    }
    return { lines, marks };
  }

  function windArrow(s, winds) {  // from the scene's corner; one level per distinct wind, labelled once
    const [wn, we] = s.wind_ne_mps, speed = Math.hypot(wn, we), key = `${wn.toFixed(1)},${we.toFixed(1)}`;
    const first = !winds.includes(key);
    if (first) winds.push(key);
    const len = Math.max(50, 0.15 * Math.max(view.span.e[1] - view.span.e[0], view.span.n[1] - view.span.n[0]));
    const e0 = view.span.e[0], n0 = view.span.n[0], z = view.top * (0.95 - 0.08 * winds.indexOf(key));
    const label = !first ? "" : speed < 0.05 ? "calm" : `wind ${speed.toFixed(1)} m/s`;
    if (speed < 0.05) return { x: [e0], y: [n0], z: [z], text: [label] };
    const ue = we / speed, un = wn / speed, e1 = e0 + len * ue, n1 = n0 + len * un, b = 0.25 * len;
    const barb = (sgn) => [e1 - b * (ue + sgn * 0.5 * un), n1 - b * (un - sgn * 0.5 * ue)];
    const [ba, bb] = [barb(1), barb(-1)];
    return { x: [e0, e1, null, e1, ba[0], null, e1, bb[0]], y: [n0, n1, null, n1, ba[1], null, n1, bb[1]],
      z: [z, z, null, z, z, null, z, z], text: [label, "", "", "", "", "", "", ""] };
  }

  function sceneTraces() {
    const traces = [], winds = [];
    const add = (s, key, trace) => { s.idx[key] = traces.length; traces.push({ legendgroup: s.label, ...trace }); };
    DATA.sources.forEach((s, k) => {
      s.idx = {};
      const climb = s.series.climb_mps;
      add(s, "path", { type: "scatter3d", mode: "lines", name: s.label, showlegend: false, x: s.east_m, y: s.north_m,
        z: s.height_m, customdata: s.rel.map((t, i) => [t, climb[i]]),
        hovertemplate: `${s.label}<br>t %{customdata[0]:.0f} s<br>height %{z:.0f} m<br>climb %{customdata[1]:+.2f} m/s<extra></extra>`,
        line: { width: 4, color: climb, colorscale: "RdBu", cmin: -3, cmax: 3, showscale: k === 0,
          colorbar: { title: { text: "climb (m/s)" }, len: 0.5, x: 0 } } });
      add(s, "marker", { type: "scatter3d", mode: "markers", name: s.label, showlegend: true, x: [s.east_m[0]],
        y: [s.north_m[0]], z: [s.height_m[0]], marker: { size: 7, color: s.color, symbol: "diamond", line: { color: "#000", width: 1 } } });
      if (s.core) {
        const c = coreAt(s, 0);
        add(s, "core", { type: "scatter3d", mode: "lines", name: `${s.label}: core line`, showlegend: false, ...c.line,
          line: { color: s.color, width: 3, dash: "dash" }, hoverinfo: "name" });
        add(s, "ring", { type: "scatter3d", mode: "lines", name: `${s.label}: thermal radius at the glider's height`,
          showlegend: false, ...c.ring, line: { color: s.color, width: 2 }, hoverinfo: "name" });
      }
      if (s.field) {
        const f = fieldAt(s, 0, s.height_m[0]);
        add(s, "fieldLines", { type: "scatter3d", mode: "lines", name: `${s.label}: living thermals`, showlegend: false,
          ...f.lines, line: { color: "rgba(120,120,120,0.6)", width: 2 }, hoverinfo: "name" });
        add(s, "fieldMarks", { type: "scatter3d", mode: "markers", name: `${s.label}: core updraft at the glider's height`,
          showlegend: false, x: f.marks.x, y: f.marks.y, z: f.marks.z, text: f.marks.w.map((w) => `${fmt(w, 2, " m/s")}`),
          hovertemplate: "core updraft %{text}<extra></extra>",
          marker: { size: f.marks.w.map((w) => 3 + 2 * Math.max(w || 0, 0)), color: f.marks.w, colorscale: "YlOrRd",
            reversescale: true, cmin: 0, cmax: 4, symbol: "square" } });
      }
      if (s.wind_ne_mps) {
        add(s, "wind", { type: "scatter3d", mode: "lines+text", name: `${s.label}: wind`, showlegend: false, ...windArrow(s, winds),
          line: { color: s.color, width: 6 }, textposition: "top center", hoverinfo: "name" });
      }
      if (s.thermals.length) {
        const at = s.thermals.map((th) => indexAt(s, th.start_s));
        add(s, "thermals", { type: "scatter3d", mode: "markers+text", name: `${s.label}: thermals`, showlegend: false,
          x: at.map((i) => s.east_m[i]), y: at.map((i) => s.north_m[i]), z: at.map((i) => s.height_m[i]),
          text: s.thermals.map((th, j) => `T${j + 1} ${fmt(th.climb_mps, 2, " m/s")}`), textposition: "top center",
          marker: { size: 4, color: s.color, symbol: "circle-open" } });
      }
    });
    return traces;
  }

  const ROWS = [["height (m)"], ["climb (m/s)"], ["bank (deg)"], ["AoA (deg)"], ["distance to core (m)"]];

  function plotTraces() {
    const traces = [];
    DATA.sources.forEach((s) => {
      const line = (row, y, name, dash) => traces.push({ type: "scatter", mode: "lines", x: s.rel, y, name: `${s.label}: ${name}`,
        legendgroup: s.label, showlegend: false, yaxis: row ? `y${row + 1}` : "y", line: { color: s.color, width: 1.5, dash } });
      const se = s.series;
      line(0, s.height_m, "height", "solid");
      line(1, se.climb_mps, "climb", "solid");
      if (se.updraft_mps) line(1, se.updraft_mps, "updraft at the glider", "dot");
      if (se.bank_rad) line(2, se.bank_rad.map(deg), "bank flown", "solid");
      if (se.bank_cmd_rad) line(2, se.bank_cmd_rad.map(deg), "bank commanded", "dash");
      if (se.alpha_rad) line(3, se.alpha_rad.map(deg), "AoA flown", "solid");
      if (se.alpha_cmd_rad) line(3, se.alpha_cmd_rad.map(deg), "AoA commanded", "dash");
      if (se.distance_m) line(4, se.distance_m, "distance to core", "solid");
    });
    return traces;
  }

  function plotLayout() {
    const layout = { margin: { l: 60, r: 10, t: 10, b: 40 }, showlegend: false, hovermode: "x",
      xaxis: { title: { text: "time from each flight's start (s)" }, anchor: "y5", range: [0, view.tMax] },
      shapes: [{ type: "line", xref: "x", yref: "paper", x0: 0, x1: 0, y0: 0, y1: 1, line: { color: "#444", width: 1 } }] };
    const gap = 0.03, h = (1 - gap * (ROWS.length - 1)) / ROWS.length;
    ROWS.forEach(([title], r) => {
      const top = 1 - r * (h + gap);
      layout[r ? `yaxis${r + 1}` : "yaxis"] = { title: { text: title, font: { size: 11 } }, domain: [top - h, top], anchor: "x" };
    });
    DATA.sources.forEach((s) => s.thermals.forEach((th) => layout.shapes.push({ type: "rect", xref: "x", yref: "paper",
      x0: th.start_s - s.time_s[0], x1: th.end_s - s.time_s[0], y0: 0, y1: 1, fillcolor: s.color, opacity: 0.12, line: { width: 0 } })));
    return layout;
  }

  function sceneLayout() {
    const ex = view.span.e[1] - view.span.e[0], ny = view.span.n[1] - view.span.n[0], m = Math.max(ex, ny, 1);
    return { margin: { l: 0, r: 0, t: 0, b: 0 }, uirevision: "keep", legend: { x: 0.01, y: 0.99 },
      scene: { xaxis: { title: { text: "east (m)" } }, yaxis: { title: { text: "north (m)" } }, zaxis: { title: { text: "height (m)" }, range: [0, view.top] },
        aspectmode: "manual", aspectratio: { x: Math.max(ex / m, 0.2), y: Math.max(ny / m, 0.2), z: Math.max(Math.min(view.top / m, 1), 0.35) } } };
  }

  function clockText(t) {
    const s0 = DATA.sources[0];
    let text = `t = ${t.toFixed(0)} s`;
    if (s0.start_utc_s !== null) {
      const sec = Math.round(s0.start_utc_s + t) % 86400;
      const two = (v) => String(v).padStart(2, "0");
      text += ` (${s0.label}: ${two(Math.floor(sec / 3600))}:${two(Math.floor(sec % 3600 / 60))}:${two(sec % 60)} UTC)`;
    }
    return text;
  }

  function describe(t) {  // the readout of every flight at t, and the clock
    readout.innerHTML = DATA.sources.map((s) => {
      const i = indexAt(s, t), se = s.series;
      return `<span style="color:${s.color}">&#9670;</span> <b>${esc(s.label)}</b>: t ${s.rel[i].toFixed(0)} s, ` +
        `height ${fmt(s.height_m[i], 0, " m")}, climb ${fmt(se.climb_mps[i], 2, " m/s")}` +
        (se.bank_rad ? `, bank ${fmt(deg(se.bank_rad[i]), 0, "&deg;")}` : "") +
        (se.alpha_rad ? `, AoA ${fmt(deg(se.alpha_rad[i]), 1, "&deg;")}` : "") +
        (se.distance_m ? `, distance to core ${fmt(se.distance_m[i], 0, " m")}` : "") +
        (s.core ? `, core updraft here ${fmt(s.core.core_updraft_mps[i], 2, " m/s")}` : "");
    }).join("<br>");
    clock.textContent = clockText(t);
  }

  async function draw(t) {
    const ids = [], xs = [], ys = [], zs = [], marks = [];
    DATA.sources.forEach((s) => {
      const i = indexAt(s, t), push = (id, p) => { ids.push(id); xs.push(p.x); ys.push(p.y); zs.push(p.z); };
      push(s.idx.marker, { x: [s.east_m[i]], y: [s.north_m[i]], z: [s.height_m[i]] });
      if (s.core) { const c = coreAt(s, i); push(s.idx.core, c.line); push(s.idx.ring, c.ring); }
      if (s.field) {
        const f = fieldAt(s, t, s.height_m[i]);
        push(s.idx.fieldLines, f.lines);
        marks.push([s.idx.fieldMarks, f.marks]);
      }
    });
    const scene = document.getElementById("scene"), plots = document.getElementById("plots");
    await Plotly.restyle(scene, { x: xs, y: ys, z: zs }, ids);
    for (const [id, m] of marks) {
      await Plotly.restyle(scene, { x: [m.x], y: [m.y], z: [m.z], text: [m.w.map((w) => fmt(w, 2, " m/s"))],
        "marker.size": [m.w.map((w) => 3 + 2 * Math.max(w || 0, 0))], "marker.color": [m.w] }, [id]);
    }
    await Plotly.relayout(plots, { "shapes[0].x0": t, "shapes[0].x1": t });
    describe(t);
  }

  let busy = false, pending = null;
  async function flush() {
    busy = true;
    try {
      while (pending !== null) { const t = pending; pending = null; await draw(t); }
    } finally { busy = false; }
    view.drawn = view.t;
  }
  function setTime(t) {
    view.t = Math.min(Math.max(Number(t), 0), view.tMax);
    slider.value = view.t;
    pending = view.t;
    return busy ? Promise.resolve() : flush();
  }

  let playing = false, last = null;
  const playButton = document.getElementById("play"), speed = document.getElementById("speed");
  function tick(now) {
    if (!playing) return;
    if (last !== null) {
      let t = view.t + (now - last) / 1000 * Number(speed.value);
      if (t >= view.tMax) { t = view.tMax; togglePlay(); }
      setTime(t);
    }
    last = now;
    requestAnimationFrame(tick);
  }
  function togglePlay() {
    playing = !playing;
    playButton.textContent = playing ? "pause" : "play";
    if (playing) { if (view.t >= view.tMax) setTime(0); last = null; requestAnimationFrame(tick); }
  }

  function linkLegend(scene, plots) {  // a click on a flight's legend entry hides or shows it everywhere
    scene.on("plotly_legendclick", (ev) => {
      const group = ev.data[ev.curveNumber].legendgroup;
      const visible = ev.data[ev.curveNumber].visible === "legendonly" ? true : "legendonly";
      for (const gd of [scene, plots]) {
        const ids = gd.data.map((tr, j) => (tr.legendgroup === group ? j : -1)).filter((j) => j >= 0);
        Plotly.restyle(gd, { visible: gd === scene ? visible : (visible === true ? true : false) }, ids);
      }
      return false;
    });
  }

  async function main() {
    const marks = { start: performance.now() };
    await loadPlotly();
    marks.plotly = performance.now();
    prepare();
    const scene = document.getElementById("scene"), plots = document.getElementById("plots");
    const config = { responsive: true, displaylogo: false };
    const sceneData = sceneTraces(), plotData = plotTraces();
    await Plotly.newPlot(scene, sceneData, sceneLayout(), config);
    marks.scene = performance.now();
    await Plotly.newPlot(plots, plotData, plotLayout(), config);
    marks.plots = performance.now();
    view.marks = marks;
    view.counts = { scene: sceneData.length, plots: plotData.length };
    view.sources = DATA.sources;
    slider.max = view.tMax;
    slider.step = Math.max(view.tMax / 2000, Math.min(...DATA.sources.map((s) => s.rel[1] - s.rel[0])));
    slider.addEventListener("input", () => setTime(slider.value));
    playButton.addEventListener("click", togglePlay);
    linkLegend(scene, plots);
    describe(0);  // the traces were made at t = 0
    view.drawn = 0;
    view.setTime = setTime;
    view.ready = true;
    view.readyMs = performance.now();
    statusEl.textContent = `${DATA.sources.length} flight(s), drawn in ${(view.readyMs / 1000).toFixed(2)} s`;
    document.body.dataset.ready = "true";
  }

  main().catch((err) => {
    statusEl.textContent = `could not draw the flights: ${err.message}`;
    console.error(err);
  });
})();
