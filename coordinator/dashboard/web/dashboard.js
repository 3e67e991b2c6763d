// dpwsweep dashboard: draws the page the path names (/, /sweep/NAME, /job/ID) from the
// JSON API under /api/ (docs/dashboard.md), and keeps it live while a sweep runs.
"use strict";

// Colour-blind-safe colours (Okabe–Ito), the same as `dpw-coordinator plot`.
const COLOURS = ["#0072b2", "#d55e00", "#009e73", "#cc79a7", "#e69f00", "#56b4e9",
                 "#000000", "#f0e442"];
const POLL_MS = 1000;        // live counts while a sweep runs
const HEAVY_POLL_MS = 5000;  // curves, tables and comparisons while it runs

const params = new URLSearchParams(location.search);
if (params.get("token")) sessionStorage.setItem("dpw_token", params.get("token"));
const token = sessionStorage.getItem("dpw_token");

async function api(path, query) {
  const q = new URLSearchParams(query || {});
  const url = "/api/" + path + (q.toString() ? "?" + q : "");
  const headers = token ? { Authorization: "Bearer " + token } : {};
  const res = await fetch(url, { headers, cache: "no-store" });
  const body = await res.json();
  if (!res.ok) throw new Error(body.error || res.statusText);
  return body;
}

function el(tag, attrs, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) {
    if (v === undefined || v === null) continue;
    if (k === "class") e.className = v;
    else if (k === "text") e.textContent = v;
    else e.setAttribute(k, v);
  }
  for (const c of children) e.append(c instanceof Node ? c : document.createTextNode(String(c)));
  return e;
}

function fmt(x, digits) {
  if (x === null || x === undefined || Number.isNaN(x)) return "–";
  if (typeof x !== "number") return String(x);
  if (Number.isInteger(x) && Math.abs(x) < 1e15) return String(x);
  return Math.abs(x) >= 1e6 || (Math.abs(x) < 1e-3 && x !== 0) ? x.toExponential(3)
                                                                : x.toFixed(digits ?? 2);
}

function fmtValue(v) {
  return typeof v === "number" ? String(Number(v.toPrecision(4))) : String(v);
}

function clock(s) {
  if (!Number.isFinite(s) || s < 0) return "?";
  s = Math.round(s);
  const h = Math.floor(s / 3600), m = Math.floor(s / 60) % 60, r = s % 60;
  return h + ":" + String(m).padStart(2, "0") + ":" + String(r).padStart(2, "0");
}

function progressBar(done, failed, total) {
  const bar = el("span", { class: "bar", title: done + " done, " + failed + " failed of " + total });
  const d = el("span");
  d.style.width = (total ? 100 * done / total : 0) + "%";
  const f = el("span", { class: "failed" });
  f.style.width = (total ? 100 * failed / total : 0) + "%";
  bar.append(f, d);
  return bar;
}

function table(id, columns, rows) {
  const t = el("table", { id });
  t.append(el("thead", {}, el("tr", {}, ...columns.map(c =>
    el("th", { class: c.num ? "num" : null, text: c.title })))));
  const tb = el("tbody");
  for (const r of rows) {
    tb.append(el("tr", {}, ...columns.map(c => {
      const v = c.value(r);
      const td = el("td", { class: c.num ? "num" : null, "data-key": c.key });
      if (c.num && typeof v === "number") td.setAttribute("data-value", String(v));
      if (v instanceof Node) td.append(v); else td.textContent = c.num ? fmt(v) : v;
      return td;
    })));
  }
  t.append(tb);
  return t;
}

// --- the sweeps page -------------------------------------------------------------

async function sweepsPage(main) {
  const data = await api("sweeps");
  document.getElementById("db").textContent = data.db;
  document.title = "dpwsweep — " + data.db;
  const rows = data.sweeps.slice().reverse();
  main.replaceChildren(
    el("h1", { text: "Sweeps" }),
    rows.length === 0 ? el("p", { class: "muted", text: "No sweeps in this DB yet." }) :
    table("sweeps", [
      { title: "sweep", key: "name", value: s => el("a", { href: "/sweep/" + encodeURIComponent(s.name), text: s.name }) },
      { title: "task", key: "task", value: s => s.task },
      { title: "state", key: "state", value: s => s.state_text || s.state },
      { title: "progress", key: "progress", value: s => progressBar(s.done, s.failed, s.n_jobs) },
      { title: "done", key: "done", num: true, value: s => s.done },
      { title: "failed", key: "failed", num: true, value: s => s.failed },
      { title: "total", key: "n_jobs", num: true, value: s => s.n_jobs },
      { title: "created", key: "created_at", value: s => s.created_at.replace("T", " ").slice(0, 19) },
      { title: "description", key: "description", value: s => s.description || "" },
    ], rows));
  return rows.some(s => s.running);
}

// --- one sweep ---------------------------------------------------------------------

const sweepView = { lineKey: null, metric: "train", charts: [], samples: [], lastHeavy: -Infinity };

function varyingKeys(cells) {
  const values = {};
  for (const c of cells) for (const [k, v] of Object.entries(c.cell)) {
    (values[k] = values[k] || new Set()).add(JSON.stringify(v));
  }
  return Object.keys(values).filter(k => values[k].size > 1);
}

function drawCurves(container, curves) {
  for (const c of sweepView.charts) c.destroy();
  sweepView.charts = [];
  container.replaceChildren();
  if (!curves.cells.length) {
    container.append(el("p", { class: "muted", text: "No job is done yet." }));
    return;
  }
  const keys = varyingKeys(curves.cells);
  const lineKey = keys.includes(sweepView.lineKey) ? sweepView.lineKey : null;
  const panels = new Map();
  for (const c of curves.cells) {
    const rest = Object.entries(c.cell).filter(([k]) => k !== lineKey && keys.includes(k));
    const title = rest.map(([k, v]) => k + "=" + fmtValue(v)).join(", ") || "all";
    if (!panels.has(title)) panels.set(title, []);
    panels.get(title).push(c);
  }
  const style = getComputedStyle(document.documentElement);
  const fg = style.getPropertyValue("--fg").trim(), grid = style.getPropertyValue("--line").trim();
  for (const [title, cells] of panels) {
    const canvas = el("canvas");
    container.append(el("div", { class: "panel" }, el("h3", { text: title }), canvas));
    const datasets = [];
    cells.forEach((c, i) => {
      const colour = COLOURS[i % COLOURS.length];
      const label = lineKey ? lineKey + "=" + fmtValue(c.cell[lineKey]) : "mean";
      const pts = (ys) => c.episode.map((e, j) => ({ x: e, y: ys[j] }));
      const lo = c.mean.map((m, j) => m - (c.ci95[j] || 0));
      const hi = c.mean.map((m, j) => m + (c.ci95[j] || 0));
      datasets.push({ label: label + " −CI", data: pts(lo), borderWidth: 0, pointRadius: 0,
                      backgroundColor: colour + "33", fill: false, hidden: false, ci: true });
      datasets.push({ label: label + " +CI", data: pts(hi), borderWidth: 0, pointRadius: 0,
                      backgroundColor: colour + "33", fill: "-1", ci: true });
      datasets.push({ label, data: pts(c.mean), borderColor: colour, backgroundColor: colour,
                      borderWidth: 1.5, pointRadius: 0, fill: false });
    });
    sweepView.charts.push(new Chart(canvas, {
      type: "line",
      data: { datasets },
      options: {
        animation: false, parsing: false, normalized: true, responsive: true,
        maintainAspectRatio: false,
        scales: { x: { type: "linear", title: { display: true, text: "episode", color: fg },
                       ticks: { color: fg }, grid: { color: grid } },
                  y: { title: { display: true, text: curves.metric + " return (mean ± 95% CI)", color: fg },
                       ticks: { color: fg }, grid: { color: grid } } },
        plugins: { legend: { labels: { color: fg, filter: (item, data) => !data.datasets[item.datasetIndex].ci } },
                   tooltip: { enabled: false } },
      },
    }));
  }
}

// The results table: the varied keys, then the numbers of `results --format json`.
function cellsTable(cells) {
  const keys = (cells.varied || []).filter(k => k !== "sweep");
  const any_test = cells.cells.some(c => c.test_n > 0);
  const cols = keys.map(k => ({ title: k, key: "cell." + k, value: c => fmtValue(c[k]) }));
  cols.push({ title: "seeds", key: "seeds_done", num: true, value: c => c.seeds_done });
  cols.push({ title: "final mean", key: "final_mean", num: true, value: c => c.final_mean });
  cols.push({ title: "± 95% CI", key: "final_ci95", num: true, value: c => c.final_ci95 });
  if (any_test) {
    cols.push({ title: "test mean", key: "test_mean", num: true, value: c => c.test_mean });
    cols.push({ title: "± 95% CI", key: "test_ci95", num: true, value: c => c.test_ci95 });
  }
  return table("cells", cols, cells.cells);
}

// The comparison: the cell keys, the two values of `by`, and the numbers of
// `compare --format json`.
function compareTable(cmp, by) {
  const rows = cmp.pairs || [];
  if (!rows.length) return el("p", { class: "muted", id: "compare-note", text: cmp.note || "Nothing to compare yet." });
  const keys = cmp.cell_keys || [];
  const cols = keys.map(k => ({ title: k, key: "cell." + k, value: r => fmtValue(r[k]) }));
  for (const k of ["a", "b"]) {
    cols.push({ title: by + " " + k, key: by + "_" + k, value: r => fmtValue(r[by + "_" + k]) });
  }
  cols.push({ title: "n a", key: "n_a", num: true, value: r => r.n_a });
  cols.push({ title: "n b", key: "n_b", num: true, value: r => r.n_b });
  cols.push({ title: "mean a", key: "mean_a", num: true, value: r => r.mean_a });
  cols.push({ title: "mean b", key: "mean_b", num: true, value: r => r.mean_b });
  cols.push({ title: "p", key: "p", num: true, value: r => r.p });
  cols.push({ title: "verdict", key: "verdict", value: r => r.verdict });
  return table("compare", cols, rows);
}

function jobLink(id, text) {
  return el("a", { href: "/job/" + encodeURIComponent(id), text: text || id.slice(0, 12) });
}

function cellText(cell) {
  return Object.entries(cell || {}).map(([k, v]) => k + "=" + fmtValue(v)).join(" ");
}

function failedTable(data) {
  if (!data.jobs.length) return el("p", { class: "muted", id: "no-failed", text: "None." });
  return table("failed", [
    { title: "cell", key: "cell", value: j => cellText(j.cell) },
    { title: "seed", key: "seed", num: true, value: j => j.seed },
    { title: "attempts", key: "attempts", num: true, value: j => j.attempts },
    { title: "error", key: "error", value: j => j.error },
    { title: "job", key: "job_id", value: j => jobLink(j.job_id) },
  ], data.jobs);
}

function ago(s) {
  if (!Number.isFinite(s)) return "–";
  return s < 90 ? Math.round(s) + " s ago" : s < 5400 ? Math.round(s / 60) + " min ago"
                                                      : Math.round(s / 3600) + " h ago";
}

function workersTable(data) {
  if (!data.workers.length) return el("p", { class: "muted", text: "No worker seen yet." });
  return table("workers", [
    { title: "worker", key: "id", value: w => w.id },
    { title: "host", key: "host", value: w => w.host },
    { title: "slots", key: "slots", num: true, value: w => w.slots },
    { title: "done", key: "done", num: true, value: w => w.done },
    { title: "holds", key: "held", num: true, value: w => w.held },
    { title: "serving", key: "serving", value: w => w.serving ? "yes" : "" },
    { title: "last report", key: "last_seen", value: w => ago(w.last_seen_age_s) },
    { title: "set aside", key: "set_aside", value: w => w.set_aside ? "set aside" : "" },
  ], data.workers);
}

// --- one job -------------------------------------------------------------------------

async function jobPage(main, id) {
  const j = await api("jobs/" + encodeURIComponent(id));
  document.title = "dpwsweep — job " + id.slice(0, 12);
  const canvas = el("canvas");
  const params = Object.entries(j.params).map(([k, v]) => ({ k, v }));
  main.replaceChildren(
    el("h1", {}, "Job ", el("span", { id: "job-id", text: j.job_id })),
    el("p", { class: "stats" },
       el("span", { id: "job-state", text: j.state }),
       el("span", {}, "task ", el("b", { text: j.task })),
       el("span", {}, "seed ", el("b", { id: "job-seed", text: j.seed })),
       el("span", {}, el("b", { text: j.episodes }), " episodes"),
       el("span", {}, el("b", { id: "job-attempts", text: j.attempts }), " attempts, last on ",
          el("b", { id: "job-worker", text: j.worker || "–" })),
       el("span", {}, fmt(j.cpu_seconds, 3), " s CPU")),
    j.error ? el("p", { class: "bad", id: "job-error", text: j.error }) : el("span"),
    el("p", {}, "In sweeps: ", ...j.sweeps.flatMap((n, i) =>
      [i ? ", " : "", el("a", { href: "/sweep/" + encodeURIComponent(n), text: n })])),
    el("h2", { text: "Curve" }),
    el("div", { class: "panel" }, canvas),
    el("h2", { text: "Attempts" }),
    table("attempts", [
      { title: "attempt", key: "attempt", num: true, value: a => a.attempt },
      { title: "worker", key: "worker", value: a => a.worker || "–" },
      { title: "outcome", key: "outcome", value: a => a.outcome },
      { title: "error", key: "error", value: a => a.error },
      { title: "at", key: "at", value: a => (a.at || "").replace("T", " ").slice(0, 19) },
    ], j.attempt_history),
    el("h2", { text: "Parameters" }),
    table("params", [{ title: "parameter", key: "name", value: r => r.k },
                     { title: "value", key: "value", value: r => fmtValue(r.v) }], params));
  const style = getComputedStyle(document.documentElement);
  const fg = style.getPropertyValue("--fg").trim(), grid = style.getPropertyValue("--line").trim();
  const pts = ys => j.curve.episode.map((e, i) => ({ x: e, y: ys[i] })).filter(p => p.y !== null);
  new Chart(canvas, {
    type: "line",
    data: { datasets: [
      { label: "train return", data: pts(j.curve.train_return), borderColor: COLOURS[0],
        backgroundColor: COLOURS[0], borderWidth: 1.5, pointRadius: 0 },
      { label: "test return", data: pts(j.curve.test_return), borderColor: COLOURS[1],
        backgroundColor: COLOURS[1], borderWidth: 1.5, pointRadius: 2, showLine: true } ]
      .filter(d => d.data.length > 0) },
    options: { animation: false, parsing: false, maintainAspectRatio: false,
               scales: { x: { type: "linear", title: { display: true, text: "episode", color: fg },
                              ticks: { color: fg }, grid: { color: grid } },
                         y: { ticks: { color: fg }, grid: { color: grid } } },
               plugins: { legend: { labels: { color: fg } } } },
  });
  return false;
}

async function sweepPage(main, name) {
  // The numbers of `status --format json`.
  const s = await api("sweeps/" + encodeURIComponent(name));
  document.title = "dpwsweep — " + s.name;
  const jobs = s.jobs;
  const now = performance.now() / 1000;
  sweepView.samples.push({ t: now, episodes: s.curve_rows });
  while (sweepView.samples.length > 1 && now - sweepView.samples[0].t > 30) sweepView.samples.shift();
  const first = sweepView.samples[0];
  const dt = now - first.t;
  const eps = dt > 0.5 ? (s.curve_rows - first.episodes) / dt : NaN;
  let root = document.getElementById("sweep-root");
  if (!root || root.dataset.name !== name) {
    root = el("div", { id: "sweep-root", "data-name": name });
    const lineSel = el("select", { id: "line-key" });
    const metricSel = el("select", { id: "metric" }, el("option", { value: "train", text: "train" }),
                         el("option", { value: "test", text: "test" }));
    lineSel.addEventListener("change", () => { sweepView.lineKey = lineSel.value; sweepView.lastHeavy = -Infinity; tick(); });
    metricSel.addEventListener("change", () => { sweepView.metric = metricSel.value; sweepView.lastHeavy = -Infinity; tick(); });
    root.append(
      el("h1", {}, el("span", { id: "sweep-name", text: s.name }), " ",
         el("span", { class: "muted", id: "sweep-task", text: "(" + s.task + ")" })),
      el("p", { id: "summary", class: "stats" }),
      el("h2", { text: "Curves" }),
      el("div", { class: "controls" },
         el("label", {}, "lines by ", lineSel), el("label", {}, "metric ", metricSel)),
      el("div", { class: "panels", id: "curves" }),
      el("h2", { text: "Final return per cell" }), el("div", { id: "cells-box" }),
      el("h2", {}, "Comparison by ", el("span", { id: "compare-key", text: "λ" })),
      el("div", { id: "compare-box" }),
      el("h2", { text: "Failed jobs" }), el("div", { id: "failed-box" }),
      el("h2", { text: "Workers" }), el("div", { id: "workers-box" }));
    main.replaceChildren(root);
  }
  const summary = document.getElementById("summary");
  summary.replaceChildren(
    el("span", {}, progressBar(jobs.done, jobs.failed, jobs.total)),
    el("span", { id: "state", text: s.shown_state }),
    el("span", {}, el("b", { id: "count-done", text: jobs.done }), " done"),
    el("span", {}, el("b", { id: "count-running", text: jobs.running }), " running"),
    el("span", {}, el("b", { id: "count-queued", text: jobs.queued }), " queued on workers"),
    el("span", { class: jobs.failed ? "bad" : null }, el("b", { id: "count-failed", text: jobs.failed }), " failed"),
    el("span", {}, "of ", el("b", { id: "count-total", text: jobs.total })),
    el("span", {}, el("b", { id: "live-workers", text: s.live_workers }), " live workers"),
    el("span", { id: "rate", text: s.running_now ? fmt(s.run.rate_jobs_per_s, 1) + " jobs/s, " + fmt(eps, 0) + " episodes/s" : "" }),
    el("span", { id: "eta", text: s.running_now && s.eta_s !== null ? "ETA " + clock(s.eta_s) : "" }));
  const heavyDue = performance.now() - sweepView.lastHeavy > (s.running_now ? HEAVY_POLL_MS : 1e12);
  if (heavyDue) {
    sweepView.lastHeavy = performance.now();
    const base = "sweeps/" + encodeURIComponent(name);
    const [curves, cells] = await Promise.all([
      api(base + "/curves", { metric: sweepView.metric }), api(base + "/cells")]);
    const keys = curves.cells.length ? varyingKeys(curves.cells) : (cells.varied || []);
    if (sweepView.lineKey === null || !keys.includes(sweepView.lineKey))
      sweepView.lineKey = keys.includes("lambda") ? "lambda" : (keys[0] || "lambda");
    const [cmp, failed, workers] = await Promise.all([
      api(base + "/compare", { metric: sweepView.metric, by: sweepView.lineKey }),
      api(base + "/jobs", { state: "failed", limit: 200 }),
      api(base + "/workers"),
    ]);
    document.getElementById("failed-box").replaceChildren(failedTable(failed));
    document.getElementById("workers-box").replaceChildren(workersTable(workers));
    const sel = document.getElementById("line-key");
    sel.replaceChildren(...keys.map(k => el("option", { value: k, text: k })));
    sel.value = sweepView.lineKey;
    drawCurves(document.getElementById("curves"), curves);
    document.getElementById("cells-box").replaceChildren(cellsTable(cells));
    document.getElementById("compare-key").textContent = cmp.by || sweepView.lineKey;
    document.getElementById("compare-box").replaceChildren(compareTable(cmp, cmp.by || "lambda"));
    // When the page was first complete, counted from navigation (bench/bench_dashboard.sh).
    if (!root.dataset.drawnMs) root.dataset.drawnMs = String(Math.round(performance.now()));
  }
  return s.running_now;
}

// --- the loop ------------------------------------------------------------------------

async function draw() {
  const main = document.getElementById("main");
  const path = location.pathname;
  if (path.startsWith("/sweep/")) return sweepPage(main, decodeURIComponent(path.slice(7)));
  if (path.startsWith("/job/")) return jobPage(main, decodeURIComponent(path.slice(5)));
  return sweepsPage(main);
}

let timer = null;
async function tick() {
  clearTimeout(timer);
  const live = document.getElementById("live");
  try {
    const running = await draw();
    live.textContent = running ? "live" : "";
    if (running) timer = setTimeout(tick, POLL_MS);
  } catch (e) {
    document.getElementById("main").replaceChildren(el("p", { class: "bad", id: "error", text: "error: " + e.message }));
  }
}

tick();
