// catcher's web page: studies with live progress (server-sent events), a
// submit form, and for one study its Pareto front (click a point for the
// design's runs and their orbit / contact-force / whirl plots) and its
// green-region map. Plain script over the JSON API; plots with Chart.js.
"use strict";

const state = { token: sessionStorage.getItem("catcher-token") || "", studies: new Map(), study: null, detail: null, charts: {} };
window.catcher = state; // for scripts and the browser test

const $ = (id) => document.getElementById(id);

function headers(extra = {}) {
  return state.token ? { ...extra, Authorization: `Bearer ${state.token}` } : extra;
}

async function api(path, options = {}) {
  const r = await fetch(path, { ...options, headers: headers(options.headers || {}) });
  if (r.status === 401) {
    $("token-panel").hidden = false;
    throw new Error("this server needs an access token");
  }
  if (!r.ok) {
    let message = `${r.status} ${r.statusText}`;
    try { const body = await r.json(); message = body.error || message; } catch (_) { /* not JSON */ }
    const e = new Error(message);
    e.status = r.status;
    throw e;
  }
  return r;
}
const getJson = async (path) => (await api(path)).json();

const isLife = (metric) => metric.startsWith("life_drops");
function fmt(v) {
  if (v === null || v === undefined) return "–";
  if (typeof v === "string") return v; // a categorical choice (the damper type) or a fidelity level
  const a = Math.abs(v);
  return a !== 0 && (a >= 1e4 || a < 1e-3) ? v.toExponential(3) : String(Math.round(v * 1e4) / 1e4);
}
const metricOf = (pairs, name) => { const p = pairs.find((m) => m[0] === name); return p ? p[1] : null; };
function fmtEta(s) {
  if (s === null || s === undefined) return "–";
  if (s < 90) return `${Math.round(s)} s`;
  return s < 5400 ? `${Math.round(s / 60)} min` : `${(s / 3600).toFixed(1)} h`;
}

// ---------- studies list ----------
function renderStudies() {
  const body = $("studies").querySelector("tbody");
  body.replaceChildren();
  const list = [...state.studies.values()].sort((a, b) => a.name.localeCompare(b.name));
  $("studies-empty").hidden = list.length > 0;
  for (const s of list) {
    const tr = document.createElement("tr");
    tr.dataset.study = s.name;
    if (state.study === s.name) tr.classList.add("selected");
    const p = s.progress;
    const cells = [
      s.name,
      s.kind || "cli",
      null,
      null,
      s.status === "running" ? fmtEta(p.eta_s) : "–",
    ];
    cells.forEach((c, i) => {
      const td = document.createElement("td");
      if (i === 2) {
        td.textContent = s.status;
        td.className = `status-${s.status}`;
        td.dataset.role = "status";
        if (s.error) td.title = s.error;
      } else if (i === 3) {
        const bar = document.createElement("progress");
        bar.max = Math.max(p.total, 1);
        bar.value = p.done + p.failed;
        bar.setAttribute("aria-label", `${p.done + p.failed} of ${p.total} runs finished`);
        td.append(bar, ` ${p.done + p.failed}/${p.total}${p.failed ? ` (${p.failed} failed)` : ""}`);
      } else {
        td.textContent = c;
      }
      tr.append(td);
    });
    const actions = document.createElement("td");
    const open = button("Open", () => openStudy(s.name));
    open.dataset.action = "open";
    actions.append(open);
    if (s.status === "queued" || s.status === "running") actions.append(button("Cancel", () => act("POST", `/studies/${encodeURIComponent(s.name)}/cancel`)));
    else actions.append(button("Delete", () => { if (confirm(`Delete study ${s.name} and its runs?`)) act("DELETE", `/studies/${encodeURIComponent(s.name)}`).then(() => { state.studies.delete(s.name); renderStudies(); }); }));
    tr.append(actions);
    body.append(tr);
  }
}

function button(label, onClick) {
  const b = document.createElement("button");
  b.type = "button";
  b.className = "link";
  b.textContent = label;
  b.addEventListener("click", onClick);
  return b;
}

async function act(method, path) {
  try { await api(path, { method }); } catch (e) { alert(e.message); }
}

async function loadStudies() {
  try {
    for (const s of await getJson("/studies")) state.studies.set(s.name, s);
    renderStudies();
  } catch (e) { console.warn(e); }
}

// Server-sent events through fetch (so the token header can be sent).
async function followEvents() {
  for (;;) {
    try {
      const r = await api("/events");
      const reader = r.body.pipeThrough(new TextDecoderStream()).getReader();
      let buffer = "";
      for (;;) {
        const { value, done } = await reader.read();
        if (done) break;
        buffer += value;
        let cut;
        while ((cut = buffer.indexOf("\n\n")) >= 0) {
          const block = buffer.slice(0, cut);
          buffer = buffer.slice(cut + 2);
          const data = block.split("\n").filter((l) => l.startsWith("data:")).map((l) => l.slice(5).trim()).join("\n");
          if (data) onSummary(JSON.parse(data));
        }
      }
    } catch (e) { console.warn("events:", e.message); }
    await new Promise((r) => setTimeout(r, 2000));
  }
}

function onSummary(s) {
  const before = state.studies.get(s.name);
  state.studies.set(s.name, s);
  renderStudies();
  if (state.study === s.name) {
    showStudyStatus(s);
    const finishedNow = before && before.progress.done !== s.progress.done;
    if (finishedNow || (before && before.status !== s.status)) refreshResults();
  }
}

// ---------- submit ----------
$("study-file").addEventListener("change", async (ev) => {
  const f = ev.target.files[0];
  if (f) $("study-text").value = await f.text();
});

$("submit-form").addEventListener("submit", async (ev) => {
  ev.preventDefault();
  const out = $("submit-status");
  out.className = "";
  out.textContent = "Submitting…";
  const text = $("study-text").value;
  const kind = $("study-kind").value;
  try {
    let path = "/studies";
    if (kind === "optimize") {
      const m = text.match(/^\s*name\s*=\s*"([^"]+)"/m);
      if (!m) throw new Error("study.name: not found in the text (the optimiser's URL names the study)");
      const budget = $("study-budget").value;
      path = `/studies/${encodeURIComponent(m[1])}/optimize${budget ? `?budget=${budget}` : ""}`;
    }
    const r = await api(path, { method: "POST", headers: { "Content-Type": "application/toml" }, body: text });
    const s = await r.json();
    state.studies.set(s.name, s);
    renderStudies();
    out.textContent = `Queued study ${s.name}.`;
    openStudy(s.name);
  } catch (e) {
    out.className = "error";
    out.textContent = e.message;
  }
});

// ---------- one study ----------
async function openStudy(name) {
  state.study = name;
  renderStudies();
  $("study-panel").hidden = false;
  $("design-panel").hidden = true;
  $("study-title").textContent = `Study ${name}`;
  try {
    state.detail = await getJson(`/studies/${encodeURIComponent(name)}`);
  } catch (e) { $("study-status").textContent = e.message; return; }
  const d = state.detail;
  showStudyStatus(d);
  fillSelect($("pareto-x"), d.metrics, d.objectives[0]);
  fillSelect($("pareto-y"), d.metrics, d.objectives[1] || d.metrics.find((m) => m !== d.objectives[0]));
  fillSelect($("map-x"), d.parameters, d.parameters[0]);
  fillSelect($("map-y"), d.parameters, d.parameters[1] || d.parameters[0]);
  refreshResults();
}

function showStudyStatus(s) {
  const p = s.progress;
  $("study-status").textContent = `${s.status}: ${p.done} of ${p.total} runs done${p.failed ? `, ${p.failed} failed` : ""}${s.status === "running" ? `, ETA ${fmtEta(p.eta_s)}` : ""}${s.error ? ` — ${s.error}` : ""}`;
}

function fillSelect(select, options, chosen) {
  select.replaceChildren(...options.map((o) => { const e = document.createElement("option"); e.value = o; e.textContent = o; return e; }));
  if (chosen) select.value = chosen;
}

for (const id of ["pareto-x", "pareto-y"]) $(id).addEventListener("change", () => drawPareto());
for (const id of ["map-x", "map-y"]) $(id).addEventListener("change", () => drawMap());

let refreshing = null;
function refreshResults() {
  clearTimeout(refreshing);
  refreshing = setTimeout(() => { drawPareto(); drawMap(); }, 200);
}

function studyPath(rest) { return `/studies/${encodeURIComponent(state.study)}/${rest}`; }
function query(kind) {
  const [x, y] = kind === "map" ? [$("map-x").value, $("map-y").value] : [$("pareto-x").value, $("pareto-y").value];
  return `x=${encodeURIComponent(x)}&y=${encodeURIComponent(y)}`;
}

async function drawPareto() {
  const msg = $("pareto-message");
  const x = $("pareto-x").value, y = $("pareto-y").value;
  let data;
  try {
    data = await getJson(studyPath(`pareto?${query("pareto")}&all=true`));
    msg.textContent = "";
  } catch (e) {
    msg.textContent = e.message;
    return;
  }
  const point = (e) => ({ x: e.x, y: e.y, design: e.design.design_index });
  const placed = data.designs.filter((e) => e.x !== null && e.y !== null);
  const front = placed.filter((e) => e.on_front).map(point).sort((a, b) => a.x - b.x);
  const dominated = placed.filter((e) => e.rank !== null && !e.on_front).map(point);
  const infeasible = placed.filter((e) => e.rank === null).map(point);
  const logX = isLife(x) && placed.every((e) => e.x > 0);
  const logY = isLife(y) && placed.every((e) => e.y > 0);
  const datasets = [
    { label: "Pareto front", data: front, showLine: true, borderColor: "#1e8c28", backgroundColor: "#1e8c28", pointRadius: 6, pointHoverRadius: 9 },
    { label: "feasible, dominated", data: dominated, backgroundColor: "#888", pointRadius: 5, pointHoverRadius: 8 },
    { label: "infeasible", data: infeasible, backgroundColor: "#c83c32", pointStyle: "crossRot", borderColor: "#c83c32", borderWidth: 2, pointRadius: 6, pointHoverRadius: 9 },
  ];
  const axis = (name, log) => ({ type: log ? "logarithmic" : "linear", title: { display: true, text: log ? `${name} (log scale)` : name } });
  state.charts.pareto?.destroy();
  state.charts.pareto = new Chart($("pareto-chart"), {
    type: "scatter",
    data: { datasets },
    options: {
      animation: false,
      maintainAspectRatio: false,
      scales: { x: axis(x, logX), y: axis(y, logY) },
      onClick: (_ev, elements) => {
        if (!elements.length) return;
        const el = elements[0];
        openDesign(datasets[el.datasetIndex].data[el.index].design);
      },
      plugins: { tooltip: { callbacks: { label: (c) => `design ${c.raw.design}: ${x} ${fmt(c.raw.x)}, ${y} ${fmt(c.raw.y)}` } } },
    },
  });
  $("pareto-chart").dataset.points = String(placed.length);
}

async function drawMap() {
  const img = $("map-image"), msg = $("map-message");
  if (!$("map-x").value) { msg.textContent = "The study has no parameters to map."; return; }
  try {
    const blob = await (await api(studyPath(`map.svg?${query("map")}`))).blob();
    if (img.src) URL.revokeObjectURL(img.src);
    img.src = URL.createObjectURL(blob);
    msg.textContent = `Green cells meet every constraint of the study; crossed cells violate one (${$("map-x").value} × ${$("map-y").value}).`;
  } catch (e) {
    img.removeAttribute("src");
    msg.textContent = e.message;
  }
}

// Downloads go through fetch, so the token header is sent.
document.addEventListener("click", async (ev) => {
  const a = ev.target.closest("a[data-download]");
  if (!a) return;
  ev.preventDefault();
  const rest = a.dataset.download;
  const kind = rest.startsWith("map") ? "map" : "pareto";
  const sep = rest.includes("?") ? "&" : "?";
  const path = rest === "designs" ? studyPath("designs") : studyPath(`${rest}${sep}${query(kind)}`);
  await save(path, `${state.study}-${a.dataset.file}`);
});

async function save(path, file) {
  try {
    const blob = await (await api(path)).blob();
    const url = URL.createObjectURL(blob);
    const link = document.createElement("a");
    link.href = url;
    link.download = file;
    link.click();
    setTimeout(() => URL.revokeObjectURL(url), 1000);
  } catch (e) { alert(e.message); }
}

// ---------- one design and its runs ----------
async function openDesign(designIndex) {
  const runs = await getJson(studyPath(`runs?design=${designIndex}`));
  $("design-panel").hidden = false;
  $("design-title").textContent = `Design ${designIndex}: ${runs[0] ? runs[0].design.map(([p, v]) => `${p} = ${fmt(v)}`).join(", ") : ""}`;
  const shown = ["peak_contact_force_n", "max_deflection_ratio", "life_drops", "backward_whirl_duration_s", "min_whirl_frequency_hz"];
  const table = $("runs-table");
  const head = ["run", "sample", "status", ...shown];
  table.querySelector("thead").replaceChildren(row(head, "th"));
  const body = table.querySelector("tbody");
  body.replaceChildren();
  for (const r of runs) {
    const tr = row([r.id, r.sample.map(([p, v]) => `${p.split(".").pop()} = ${fmt(v)}`).join(", "), r.status, ...shown.map((m) => fmt(metricOf(r.metrics, m)))], "td");
    tr.dataset.run = r.id;
    tr.title = r.error || "";
    tr.tabIndex = 0;
    tr.addEventListener("click", () => openRun(r.id));
    tr.addEventListener("keydown", (e) => { if (e.key === "Enter") openRun(r.id); });
    body.append(tr);
  }
  const first = runs.find((r) => r.status === "done") || runs[0];
  if (first) await openRun(first.id);
}

function row(values, cell) {
  const tr = document.createElement("tr");
  for (const v of values) { const c = document.createElement(cell); c.textContent = v; tr.append(c); }
  return tr;
}

function parseCsv(text) {
  const lines = text.trim().split("\n");
  const header = lines[0].split(",");
  const columns = header.map(() => []);
  const step = Math.max(1, Math.floor((lines.length - 1) / 2000));
  for (let i = 1; i < lines.length; i += step) {
    const cells = lines[i].split(",");
    cells.forEach((c, k) => columns[k].push(Number(c)));
  }
  return Object.fromEntries(header.map((h, k) => [h, columns[k]]));
}

const COLORS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd"];

async function openRun(id) {
  for (const tr of $("runs-table").querySelectorAll("tbody tr")) tr.classList.toggle("selected", tr.dataset.run === String(id));
  $("run-plots").hidden = false;
  $("run-title").textContent = `Run ${id}`;
  $("run-summary-link").onclick = (e) => { e.preventDefault(); save(`/runs/${id}`, `run-${id}-summary.json`); };
  $("run-history-link").onclick = (e) => { e.preventDefault(); save(`/runs/${id}/history.csv`, `run-${id}-history.csv`); };
  let h;
  try {
    h = parseCsv(await (await api(`/runs/${id}/history.csv`)).text());
  } catch (e) {
    $("run-title").textContent = `Run ${id}: ${e.message}`;
    return;
  }
  const t = h.time_s;
  const bearings = Object.keys(h).filter((k) => k.endsWith("_shaft_y_m")).map((k) => k.slice(0, -"_shaft_y_m".length));
  const series = (col, scale) => bearings.map((b, i) => ({
    label: b, data: h[`${b}_${col}`].map((v, k) => ({ x: t[k], y: v * scale })), showLine: true, pointRadius: 0, borderWidth: 1.2, borderColor: COLORS[i % 4],
  }));
  const orbit = bearings.map((b, i) => ({
    label: b, data: h[`${b}_shaft_y_m`].map((v, k) => ({ x: v * 1e3, y: h[`${b}_shaft_z_m`][k] * 1e3 })), showLine: true, pointRadius: 0, borderWidth: 1, borderColor: COLORS[i % 4],
  }));
  const draw = (key, canvas, datasets, xTitle, yTitle, title, bound) => {
    state.charts[key]?.destroy();
    const scale = (text) => ({ title: { display: true, text }, ...(bound ? { min: -bound, max: bound } : {}) });
    state.charts[key] = new Chart($(canvas), {
      type: "scatter",
      data: { datasets },
      options: {
        animation: false, maintainAspectRatio: !!bound, aspectRatio: 1, parsing: false,
        plugins: { title: { display: true, text: title } },
        scales: { x: scale(xTitle), y: scale(yTitle) },
      },
    });
    $(canvas).dataset.ready = "true";
  };
  // Equal axes, centred on the bearing: the orbit's shape is the point.
  const reach = Math.max(1e-3, ...orbit.flatMap((d) => d.data.map((p) => Math.max(Math.abs(p.x), Math.abs(p.y))))) * 1.05;
  draw("orbit", "orbit-chart", orbit, "shaft y [mm]", "shaft z [mm]", "Orbit in the AB", reach);
  draw("force", "force-chart", series("contact_force_n", 1), "time [s]", "contact force [N]", "Contact force");
  draw("whirl", "whirl-chart", series("whirl_hz", 1), "time [s]", "whirl frequency [Hz] (< 0: backward)", "Whirl");
  $("run-plots").dataset.run = String(id);
}

// ---------- token ----------
$("token-form").addEventListener("submit", (ev) => {
  ev.preventDefault();
  state.token = $("token-input").value.trim();
  sessionStorage.setItem("catcher-token", state.token);
  $("token-panel").hidden = true;
  loadStudies();
});

loadStudies();
followEvents();
