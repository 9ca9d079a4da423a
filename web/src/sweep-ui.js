// The sweep: a few keys with ranges, written as a sweep file, run by the library in a Web
// Worker a chunk at a time, shown as a scatter whose points open their run.
import { drawScatter } from "./plots.js";

export function setupSweep({ state, $, runCase }) {
  let worker = null;
  let result = null; // {names, values: number[][], csv, cases}
  let numericKeys = [];

  function keyRow(key = "", start = "", stop = "", step = "") {
    const row = document.createElement("div");
    row.className = "row sweep-key";
    const select = document.createElement("select");
    select.className = "sweep-key-name";
    for (const k of numericKeys) select.append(new Option(k.path, k.path));
    if (key) select.value = key;
    const input = (cls, v, label) => {
      const i = document.createElement("input");
      i.className = cls; i.value = v; i.setAttribute("aria-label", label);
      return i;
    };
    const remove = document.createElement("button");
    remove.type = "button"; remove.textContent = "remove";
    remove.addEventListener("click", () => { row.remove(); showToml(); });
    row.append(select, input("sweep-start", start, "start"), input("sweep-stop", stop, "stop"),
      input("sweep-step", step, "step"), remove);
    row.addEventListener("change", showToml);
    select.addEventListener("change", () => defaults(row));
    $("sweep-keys").append(row);
    if (!start) defaults(row);
    return row;
  }

  /** A range around the key's value: ±20 % in 10 steps. */
  function defaults(row) {
    const k = numericKeys.find((k) => k.path === row.querySelector(".sweep-key-name").value);
    const v = Number(state.edits.get(k?.path) ?? k?.value);
    if (!Number.isFinite(v)) return;
    const [a, b] = v === 0 ? [0, 1] : [0.8 * v, 1.2 * v].sort((x, y) => x - y);
    const round = (x) => Number(x.toPrecision(6));
    row.querySelector(".sweep-start").value = round(a);
    row.querySelector(".sweep-stop").value = round(b);
    row.querySelector(".sweep-step").value = round((b - a) / 10);
    showToml();
  }

  function sweepToml() {
    const cycle = $("sweep-cycle").value;
    const lines = [`# The page's sweep: the vehicle with the page's edits, as vehicle.toml.`,
      `vehicle = "vehicle.toml"`, `cycles = [${JSON.stringify(cycle)}]`];
    for (const row of $("sweep-keys").querySelectorAll(".sweep-key")) {
      const q = (c) => row.querySelector(c).value.trim();
      lines.push("", "[[parameter]]", `key = ${JSON.stringify(q(".sweep-key-name"))}`,
        `start = ${q(".sweep-start")}`, `stop = ${q(".sweep-stop")}`, `step = ${q(".sweep-step")}`);
    }
    return lines.join("\n") + "\n";
  }

  function showToml() { $("sweep-toml").textContent = sweepToml(); }

  function setRunning(running) {
    $("sweep-run").disabled = running;
    $("sweep-cancel").disabled = !running;
  }

  function start() {
    $("sweep-error").textContent = "";
    let vehicleText;
    try { vehicleText = state.vehicle.to_toml(); } catch (e) { $("sweep-error").textContent = e.message; return; }
    const files = { "vehicle.toml": vehicleText };
    if (state.cycleSource?.kind === "upload" && $("sweep-cycle").value === state.cycleSource.name)
      files[state.cycleSource.name] = state.cycleSource.text;
    worker?.terminate();
    worker = new Worker(new URL("./worker.js", import.meta.url), { type: "module" });
    result = { names: [], values: [], csv: [], header: "", cases: 0, started: performance.now() };
    window.evsimPage.sweep = { status: "starting", done: 0, total: 0, progress: [] };
    setRunning(true);
    $("sweep-progress").value = 0;
    worker.onmessage = (e) => onMessage(e.data);
    worker.onerror = (e) => { e.preventDefault(); fail(e.message ?? "the sweep's worker stopped"); };
    worker.postMessage({ toml: sweepToml(), files });
  }

  function fail(message) {
    $("sweep-error").textContent = message;
    window.evsimPage.sweep.status = "failed";
    setRunning(false);
    worker?.terminate();
    worker = null;
  }

  function onMessage(m) {
    const info = window.evsimPage.sweep;
    if (m.type === "error") return fail(m.message);
    if (m.type === "start") {
      result.names = m.names; result.header = m.header; result.total = m.total;
      info.total = m.total; info.status = "running";
      $("sweep-progress").max = m.total;
      fillFigures(m.names.slice(m.parameters));
      result.parameters = m.parameters;
      return;
    }
    if (m.type === "rows") {
      const width = result.names.length;
      for (let i = 0; i < m.values.length; i += width) result.values.push(Array.from(m.values.subarray(i, i + width)));
      result.csv.push(m.csv);
      info.done = m.done;
      info.progress.push(m.done);
      $("sweep-progress").value = m.done;
      $("sweep-status").textContent = `${m.done} of ${result.total} cases`;
      return;
    }
    if (m.type === "done") {
      const seconds = (performance.now() - result.started) / 1000;
      info.status = "done"; info.seconds = seconds;
      $("sweep-status").textContent = `${result.total} cases in ${seconds.toFixed(2)} s (${(result.total / seconds).toFixed(0)} runs/s)`;
      setRunning(false);
      worker.terminate(); worker = null;
      const a = $("dl-sweep");
      if (a.href.startsWith("blob:")) URL.revokeObjectURL(a.href);
      a.href = URL.createObjectURL(new Blob([result.header + "\n" + result.csv.join("")], { type: "text/csv" }));
      plot();
    }
  }

  function fillFigures(names) {
    const sel = $("sweep-figure");
    const keep = sel.value;
    sel.replaceChildren(...names.map((n) => new Option(n, n)));
    const preferred = ["fuel_economy_mpg", "consumption_wh_per_mi", keep].filter((n) => names.includes(n));
    if (preferred.length) sel.value = preferred[preferred.length - 1] === keep ? keep : preferred[0];
  }

  function plot() {
    if (!result?.values.length) return;
    const yName = $("sweep-figure").value;
    const xi = 0, yi = result.names.indexOf(yName);
    const x = result.values.map((r) => r[xi]);
    const y = result.values.map((r) => r[yi]);
    const describe = (i) => result.names.slice(0, result.parameters)
      .map((n, j) => [n, result.values[i][j]]);
    drawScatter($("sweep-plot"), result.names[xi], yName, x, y,
      (i) => { $("sweep-hover").textContent = `case ${i}: ${describe(i).map(([n, v]) => `${n} = ${v}`).join(", ")} → ${yName} = ${y[i]}`; },
      (i) => runCase(`case ${i}`, describe(i)));
  }

  $("sweep-add").addEventListener("click", () => keyRow());
  $("sweep-run").addEventListener("click", start);
  $("sweep-cancel").addEventListener("click", () => {
    worker?.terminate(); worker = null;
    const info = window.evsimPage.sweep;
    info.status = "cancelled";
    $("sweep-status").textContent = `cancelled after ${info.done} of ${info.total} cases`;
    setRunning(false);
  });
  $("sweep-figure").addEventListener("change", plot);
  $("sweep-cycle").addEventListener("change", showToml);

  return {
    vehicleChanged(keys) {
      numericKeys = keys.filter((k) => /^-?[0-9.]+(e-?[0-9]+)?$/i.test(k.value));
      if (!$("sweep-keys").children.length) {
        const mass = numericKeys.find((k) => k.path === "body.mass_kg") ?? numericKeys[0];
        if (mass) keyRow(mass.path);
      } else {
        for (const sel of $("sweep-keys").querySelectorAll(".sweep-key-name")) {
          const keep = sel.value;
          sel.replaceChildren(...numericKeys.map((k) => new Option(k.path, k.path)));
          sel.value = keep;
        }
      }
      showToml();
    },
    keyRow,
  };
}
