// The page: a vehicle (picked, uploaded, edited), a cycle, runs kept for comparison, the label,
// and a sweep in a Web Worker. All physics and file handling is the library's (pkg/), compiled
// to WebAssembly; this file only wires the page to it.
import init, * as evsim from "./pkg/evsim_web.js";
import { drawRuns, drawLedger, COLOURS } from "./plots.js";
import { fillEditor, filterEditor } from "./editor.js";
import { setupSweep } from "./sweep-ui.js";

const $ = (id) => document.getElementById(id);

// What the page holds; `window.evsimPage` shows it to the browser test.
const state = {
  source: null,        // {kind: "shipped"|"fleet"|"upload", file, text}
  vehicle: null,       // evsim.WebVehicle (with the edits set)
  edits: new Map(),    // key → value, in the order set
  cycle: null,         // evsim.WebCycle
  cycleSource: null,   // {kind: "builtin"|"upload", name, text}
  runs: [],            // {label, summary, summaryText, columns, csv, ms}
  label: null,
};
window.evsimPage = { state, ready: false, errors: [] };

function showError(message) {
  window.evsimPage.errors.push(String(message));
  const bar = $("error-bar");
  bar.textContent = String(message);
  bar.hidden = false;
}
window.addEventListener("error", (e) => showError(e.message));
window.addEventListener("unhandledrejection", (e) => showError(e.reason?.message ?? e.reason));

/** Runs `f`; a thrown library error goes into the element `errorId` instead. */
function attempt(errorId, f) {
  const out = $(errorId);
  try {
    const v = f();
    out.textContent = "";
    return v;
  } catch (e) {
    out.textContent = e?.message ?? String(e);
    return undefined;
  }
}

async function fetchText(path) {
  const r = await fetch(path);
  if (!r.ok) throw new Error(`${path}: ${r.status} ${r.statusText}`);
  return r.text();
}

// ---- vehicles ----

async function listVehicles() {
  const pick = $("vehicle-pick");
  const shipped = JSON.parse(await fetchText("vehicles/index.json"));
  const group = (label) => { const g = document.createElement("optgroup"); g.label = label; pick.append(g); return g; };
  const g1 = group("Shipped vehicles");
  for (const v of shipped) g1.append(new Option(v.name, `shipped:${v.file}`));
  try {
    const fleet = parseCsv(await fetchText("fleet/index.csv"));
    const g2 = group("EPA 2022 test car list (imported)");
    for (const row of fleet) {
      if (row.status !== "ok" || !row.file) continue;
      const measured = row.udds_wh_per_mi ? `, UDDS ${row.udds_wh_per_mi} Wh/mi measured` : "";
      g2.append(new Option(`${row.make} ${row.model}${measured}`, `fleet:${row.file}`));
    }
  } catch {
    // A page built without the fleet lists the shipped vehicles alone.
  }
}

/** A small CSV reader for the fleet's index (quoted fields with doubled quotes). */
function parseCsv(text) {
  const rows = [];
  let field = "", row = [], quoted = false;
  for (let i = 0; i < text.length; i++) {
    const c = text[i];
    if (quoted) {
      if (c === '"' && text[i + 1] === '"') { field += '"'; i++; }
      else if (c === '"') quoted = false;
      else field += c;
    } else if (c === '"') quoted = true;
    else if (c === ",") { row.push(field); field = ""; }
    else if (c === "\n") { row.push(field); rows.push(row); row = []; field = ""; }
    else if (c !== "\r") field += c;
  }
  if (field !== "" || row.length) { row.push(field); rows.push(row); }
  const [header, ...body] = rows;
  return body.map((r) => Object.fromEntries(header.map((h, i) => [h, r[i] ?? ""])));
}

async function pickVehicle(value, edits = []) {
  const [kind, file] = value.split(/:(.*)/s);
  const folder = kind === "fleet" ? "fleet" : "vehicles";
  const text = await fetchText(`${folder}/${file}`);
  if (loadVehicle({ kind, file, text }, edits)) $("vehicle-pick").value = value;
}

function loadVehicle(source, edits = []) {
  const v = attempt("vehicle-error", () => new evsim.WebVehicle(source.file, source.text));
  if (!v) return false;
  state.source = source;
  state.vehicle?.free();
  state.vehicle = v;
  state.edits = new Map();
  for (const [key, value] of edits) tryEdit(key, value);
  refreshVehicle();
  return true;
}

/** Sets `key = value` on the vehicle; returns null, or the library's message. */
function tryEdit(key, value) {
  try {
    const next = state.vehicle.with(key, value);
    state.vehicle.free();
    state.vehicle = next;
    state.edits.set(key, value);
    $("edit-count").textContent = state.edits.size;
    $("vehicle-warn").textContent = state.vehicle.implausible().join("\n");
    saveUrl();
    return null;
  } catch (e) {
    return e?.message ?? String(e);
  }
}

function refreshVehicle() {
  const keys = JSON.parse(state.vehicle.keys_json());
  state.keys = keys;
  $("key-count").textContent = keys.length;
  $("edit-count").textContent = state.edits.size;
  $("vehicle-warn").textContent = state.vehicle.implausible().join("\n");
  fillEditor($("key-editor").tBodies[0], keys, state.edits, tryEdit);
  filterEditor($("key-editor").tBodies[0], $("key-filter").value);
  sweepUi?.vehicleChanged(keys);
  saveUrl();
}

// ---- cycles ----

function listCycles() {
  for (const id of ["cycle-pick", "sweep-cycle"]) {
    for (const name of evsim.cycles()) $(id).append(new Option(name, name));
  }
}

function pickCycle(name) {
  const c = attempt("cycle-error", () => evsim.WebCycle.builtin(name));
  if (!c) return;
  state.cycle?.free();
  state.cycle = c;
  state.cycleSource = { kind: "builtin", name };
  saveUrl();
}

function uploadCycle(name, text) {
  const c = attempt("cycle-error", () => evsim.WebCycle.from_csv(name, text));
  if (!c) return false;
  state.cycle?.free();
  state.cycle = c;
  state.cycleSource = { kind: "upload", name, text };
  const pick = $("cycle-pick");
  [...pick.options].filter((o) => o.dataset.upload).forEach((o) => o.remove());
  const opt = new Option(`${name} (uploaded)`, `upload:${name}`);
  opt.dataset.upload = "1";
  pick.append(opt);
  pick.value = opt.value;
  return true;
}

// ---- runs ----

const PLOTTED = ["time_s", "target_speed_kmh", "speed_kmh", "wheel_power_w", "motor_power_w",
  "battery_power_w", "soc", "battery_current_a", "battery_voltage_v", "engine_speed_rpm",
  "gear", "shaft_power_w", "fuel_power_w"];

/** The ambient temperature the runs are soaked at, °C, or undefined (isothermal). */
function ambient() {
  const t = $("ambient").value.trim();
  return t === "" ? undefined : Number(t);
}

/** Runs the vehicle on the cycle; `label` names the run. Returns the run or undefined. */
function runNow(label, vehicle = state.vehicle) {
  const mode = $("mode").value;
  const dt = Number($("time-step").value);
  return attempt("run-error", () => {
    const t0 = performance.now();
    const r = evsim.run(vehicle, state.cycle, mode, dt, 1, ambient());
    const ms = performance.now() - t0;
    const summaryText = r.summary_json();
    const columns = {};
    for (const name of r.column_names()) if (PLOTTED.includes(name)) columns[name] = r.column(name);
    const csv = r.timeseries_csv();
    const thermalCsv = r.thermal_csv();
    r.free();
    const soaked = ambient() === undefined ? "" : ` · ${ambient()} °C`;
    const run = { label: label ?? `${vehicle.name} · ${state.cycle.name} · ${mode}${soaked}`,
      summary: JSON.parse(summaryText), summaryText, columns, csv, thermalCsv, ms };
    if (!$("overlay").checked) state.runs = [];
    state.runs.push(run);
    if (state.runs.length > COLOURS.length) state.runs.shift();
    showRuns();
    return run;
  });
}

function href(id, text, type) {
  const a = $(id);
  if (a.href.startsWith("blob:")) URL.revokeObjectURL(a.href);
  if (text == null) { a.removeAttribute("href"); a.setAttribute("aria-disabled", "true"); return; }
  a.href = URL.createObjectURL(new Blob([text], { type }));
  a.setAttribute("aria-disabled", "false");
}

// The summary's figures the table shows, when the run has them; a battery's not for a run on
// fuel (its summary fills them from the fuel's energy).
const BATTERY = new Set(["consumption_wh_per_mi", "consumption_wh_per_mi_wall", "mpge_unadjusted",
  "range_km", "soc_final", "regen_energy_wh"]);
const FIGURES = [
  ["distance_km", "distance, km"], ["duration_s", "duration, s"],
  ["consumption_wh_per_mi", "consumption, Wh/mi (battery)"],
  ["consumption_wh_per_mi_wall", "consumption, Wh/mi (wall)"], ["mpge_unadjusted", "MPGe, unadjusted"],
  ["range_km", "range, km (usable energy over this cycle's consumption, unadjusted)"],
  ["soc_final", "final state of charge"], ["regen_energy_wh", "regeneration, Wh"],
  ["friction_brake_energy_wh", "friction braking, Wh"], ["trace_miss_max_kmh", "largest trace miss, km/h"],
  ["fuel.fuel_economy_mpg", "fuel economy, mpg (unadjusted)"], ["fuel.fuel_l_per_100km", "fuel, L/100 km"],
  ["fuel.co2_g_per_mi", "CO2, g/mi"], ["fuel.shifts", "shifts"],
  ["ledger.closure_relative_error", "ledger closure, relative"],
];
const at = (o, path) => (o.fuel && BATTERY.has(path)
  ? undefined : path.split(".").reduce((v, k) => (v == null ? v : v[k]), o));

function showRuns() {
  const runs = state.runs;
  const last = runs[runs.length - 1];
  $("run-status").textContent = last
    ? `${last.label}: ran in ${last.ms.toFixed(2)} ms in this page` : "";
  href("dl-summary", last?.summaryText, "application/json");
  href("dl-timeseries", last?.csv, "text/csv");
  href("dl-thermal", last?.thermalCsv, "text/csv");
  const table = $("summary");
  table.replaceChildren();
  if (last) {
    const head = table.insertRow();
    head.append(th("figure"), ...runs.map((r, k) => th(`#${k + 1} ${r.label}`, COLOURS[k % COLOURS.length])));
    if (runs.length > 1) head.append(th(`#${runs.length} against #1`));
    for (const [path, name] of FIGURES) {
      const values = runs.map((r) => at(r.summary, path));
      if (values.every((v) => typeof v !== "number")) continue;
      const tr = table.insertRow();
      tr.dataset.figure = path;
      tr.append(td(name), ...values.map((v) => td(fmt(v))));
      if (runs.length > 1) tr.append(td(difference(values[0], values[values.length - 1])));
    }
  }
  drawRuns($("plots"), runs);
  drawLedger($("ledger"), runs);
}

function th(text, colour) { const e = document.createElement("th"); e.textContent = text; if (colour) e.style.color = colour; return e; }
function td(text) { const e = document.createElement("td"); e.textContent = text; return e; }
function fmt(v) { return typeof v !== "number" ? "" : Math.abs(v) >= 1e4 || (v !== 0 && Math.abs(v) < 1e-3) ? v.toExponential(4) : v.toFixed(Math.abs(v) >= 100 ? 1 : 4); }

/** The change from `a` to `b`: in percent of `a`, but where `a` is near zero (under a
 *  millionth of the larger) the difference alone, since a percentage of it means nothing. */
function difference(a, b) {
  if (typeof a !== "number" || typeof b !== "number") return "";
  const d = b - a;
  const big = Math.max(Math.abs(a), Math.abs(b));
  if (big === 0) return "0";
  if (Math.abs(a) < 1e-6 * big || Math.abs(a) < 1e-12) return `${d >= 0 ? "+" : ""}${fmt(d)}`;
  return `${d >= 0 ? "+" : ""}${fmt(d)} (${d >= 0 ? "+" : ""}${((100 * d) / Math.abs(a)).toFixed(2)} %)`;
}

function showLabel() {
  const text = attempt("run-error", () => state.vehicle.label_json());
  if (text == null) return;
  state.label = JSON.parse(text);
  href("dl-label", text, "application/json");
  const l = state.label;
  const lines = [];
  if (l.fuel) {
    const f = l.fuel;
    lines.push(`${l.vehicle}: EPA label (${f.method}), ${f.fuel}`);
    lines.push(`city ${f.city_mpg.toFixed(1)} mpg, highway ${f.highway_mpg.toFixed(1)} mpg, combined ${f.combined_mpg.toFixed(1)} mpg, CO2 ${f.co2_g_per_mi.toFixed(0)} g/mi`);
    lines.push(`from FTP ${f.ftp_mpg_unadjusted.toFixed(1)} and HWFET ${f.hwfet_mpg_unadjusted.toFixed(1)} mpg unadjusted`);
  } else {
    lines.push(`${l.vehicle}: EPA label (two-cycle, derived: 0.7 × unadjusted)`);
    lines.push(`combined ${l.combined_mpge_adjusted.toFixed(0)} MPGe, ${l.combined_kwh_per_100mi.toFixed(1)} kWh/100 mi at the wall`);
    lines.push(`range ${l.range_mi.toFixed(0)} mi (${l.range_km.toFixed(0)} km): usable ${l.usable_energy_kwh.toFixed(1)} kWh over the combined adjusted consumption`);
  }
  const pre = document.createElement("pre");
  pre.textContent = lines.join("\n");
  $("label-out").replaceChildren(pre);
}

// ---- the URL holds the vehicle, its edits, the cycle and the mode ----

let restoring = false;
function saveUrl() {
  if (restoring || !state.source) return;
  const p = new URLSearchParams();
  if (state.source.kind !== "upload") p.set("v", `${state.source.kind}:${state.source.file}`);
  for (const [k, v] of state.edits) p.append("set", `${k}=${v}`);
  if (state.cycleSource?.kind === "builtin") p.set("c", state.cycleSource.name);
  p.set("m", $("mode").value);
  p.set("dt", $("time-step").value);
  if (ambient() !== undefined) p.set("t", $("ambient").value);
  history.replaceState(null, "", `#${p}`);
}

async function restoreUrl() {
  const p = new URLSearchParams(location.hash.slice(1));
  restoring = true;
  try {
    if (p.get("m")) $("mode").value = p.get("m");
    if (p.get("dt")) $("time-step").value = p.get("dt");
    if (p.get("t")) $("ambient").value = p.get("t");
    const c = p.get("c") ?? "udds";
    $("cycle-pick").value = c;
    pickCycle(c);
    const edits = p.getAll("set").map((s) => s.split(/=(.*)/s).slice(0, 2));
    const first = $("vehicle-pick").options[0]?.value;
    const v = p.get("v") ?? first;
    try {
      await pickVehicle(v, edits);
    } catch (e) {
      // A link to a vehicle this page does not have: say so, and open the first.
      await pickVehicle(first);
      $("vehicle-error").textContent = `${v}: ${e?.message ?? e}; opened ${first} instead`;
    }
  } finally {
    restoring = false;
  }
  saveUrl();
}

let sweepUi = null;

async function main() {
  await init();
  $("version").textContent = `${evsim.version()} (WebAssembly)`;
  listCycles();
  await listVehicles();
  sweepUi = setupSweep({ state, $, evsim, runCase: (label, edits) => {
    let v = state.vehicle;
    const made = [];
    for (const [k, value] of edits) { v = v.with(k, String(value)); made.push(v); }
    const run = runNow(label, v);
    made.forEach((m) => m.free());
    return run;
  } });
  $("vehicle-pick").addEventListener("change", (e) => pickVehicle(e.target.value));
  $("vehicle-upload").addEventListener("change", async (e) => {
    const f = e.target.files[0];
    if (f) loadVehicle({ kind: "upload", file: f.name, text: await f.text() });
  });
  $("download-toml").addEventListener("click", () => {
    const text = attempt("vehicle-error", () => state.vehicle.to_toml());
    if (text == null) return;
    const a = document.createElement("a");
    a.href = URL.createObjectURL(new Blob([text], { type: "text/plain" }));
    a.download = state.source.file.replace(/\.toml$/, "") + (state.edits.size ? "-edited.toml" : ".toml");
    a.click();
  });
  $("key-filter").addEventListener("input", (e) => filterEditor($("key-editor").tBodies[0], e.target.value));
  $("cycle-pick").addEventListener("change", (e) => { if (!e.target.value.startsWith("upload:")) pickCycle(e.target.value); });
  $("cycle-upload").addEventListener("change", async (e) => {
    const f = e.target.files[0];
    if (f) uploadCycle(f.name, await f.text());
  });
  $("mode").addEventListener("change", saveUrl);
  $("time-step").addEventListener("change", saveUrl);
  $("ambient").addEventListener("change", saveUrl);
  $("run").addEventListener("click", () => runNow());
  $("label").addEventListener("click", showLabel);
  $("clear-runs").addEventListener("click", () => { state.runs = []; showRuns(); });
  await restoreUrl();
  showRuns();
  window.evsimPage.ready = true;
  document.body.dataset.ready = "1";
}

window.evsimPage.api = { runNow, uploadCycle, loadVehicle, tryEdit, pickVehicle };
window.evsimPage.evsim = evsim;
main().catch((e) => showError(e?.message ?? e));
