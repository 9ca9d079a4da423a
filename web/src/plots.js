// The run's charts (uPlot) and the ledger's bars: every run kept for comparison drawn over the
// others, one colour a run.
import uPlot from "./vendor/uPlot.esm.js";

export const COLOURS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"];

// Each chart: its title, its y axis and the time-series columns it draws (those a run has).
const CHARTS = [
  { id: "speed", title: "Speed, km/h", columns: ["target_speed_kmh", "speed_kmh"] },
  { id: "power", title: "Power, kW", scale: 1e-3,
    columns: ["wheel_power_w", "motor_power_w", "battery_power_w", "shaft_power_w", "fuel_power_w"] },
  { id: "soc", title: "State of charge", columns: ["soc"] },
  { id: "current", title: "Battery current, A", columns: ["battery_current_a"] },
  { id: "voltage", title: "Battery voltage, V", columns: ["battery_voltage_v"] },
  { id: "engine", title: "Engine speed, rpm", columns: ["engine_speed_rpm"] },
  { id: "gear", title: "Gear", columns: ["gear"] },
];
const DASHES = [[], [6, 3], [2, 2], [10, 3, 2, 3], [1, 3]];

let charts = [];

/** Draws `runs` (each {label, columns: {name: Float64Array}}) into `host`. */
export function drawRuns(host, runs) {
  for (const c of charts) c.destroy();
  charts = [];
  host.replaceChildren();
  const width = Math.max(320, host.clientWidth || 900);
  for (const chart of CHARTS) {
    const tables = [];
    const series = [{ label: "time, s" }];
    runs.forEach((run, k) => {
      const time = run.columns.time_s;
      const present = chart.columns.filter((c) => run.columns[c]);
      if (!time || present.length === 0) return;
      const scale = chart.scale ?? 1;
      tables.push([time, ...present.map((c) => scale === 1 ? run.columns[c] : run.columns[c].map((v) => v * scale))]);
      present.forEach((c, j) => series.push({
        label: `#${k + 1} ${c}`,
        stroke: COLOURS[k % COLOURS.length],
        dash: DASHES[j % DASHES.length],
        width: 1.2,
        spanGaps: true,
        points: { show: false },
      }));
    });
    if (tables.length === 0) continue;
    const data = tables.length === 1 ? tables[0] : uPlot.join(tables);
    const div = document.createElement("div");
    div.id = `plot-${chart.id}`;
    host.append(div);
    const opts = {
      title: chart.title, width, height: 220, series,
      scales: { x: { time: false } },
      axes: [{ label: "time, s" }, {}],
      legend: { live: true },
    };
    charts.push(new uPlot(opts, data, div));
  }
}

/** The energy ledger's lines as bars, a bar per run and line. */
export function drawLedger(host, runs) {
  host.replaceChildren();
  const lines = new Set();
  for (const run of runs) for (const [k, v] of Object.entries(run.summary.ledger ?? {}))
    if (k.endsWith("_wh") && typeof v === "number") lines.add(k);
  const max = Math.max(1e-9, ...runs.flatMap((r) => [...lines].map((k) => Math.abs(r.summary.ledger?.[k] ?? 0))));
  for (const line of lines) {
    const row = document.createElement("div");
    row.className = "bar-row";
    const name = document.createElement("span");
    name.textContent = line;
    const bars = document.createElement("div");
    bars.className = "bars";
    runs.forEach((run, k) => {
      const v = run.summary.ledger?.[line];
      if (typeof v !== "number") return;
      const bar = document.createElement("div");
      bar.style.width = `${(70 * Math.abs(v)) / max}%`;
      bar.style.background = COLOURS[k % COLOURS.length];
      bar.title = `${run.label}: ${v.toFixed(2)} Wh`;
      const label = document.createElement("span");
      label.textContent = `${v.toFixed(1)}`;
      bars.append(bar, label);
    });
    row.append(name, bars);
    host.append(row);
  }
}

let scatter = null;

/** A sweep's scatter: `x` against `y`, points only; `onHover(i)` and `onPick(i)` get the index
 *  into the given arrays of the point under the cursor. */
export function drawScatter(host, xName, yName, x, y, onHover, onPick) {
  scatter?.destroy();
  host.replaceChildren();
  const order = [...x.keys()].filter((i) => Number.isFinite(x[i]) && Number.isFinite(y[i]))
    .sort((a, b) => x[a] - x[b]);
  const xs = order.map((i) => x[i]);
  const ys = order.map((i) => y[i]);
  const opts = {
    title: `${yName} against ${xName}`, width: Math.max(320, host.clientWidth || 900), height: 320,
    scales: { x: { time: false } },
    series: [{ label: xName }, { label: yName, stroke: COLOURS[0], paths: () => null,
      points: { show: true, size: 5, fill: COLOURS[0] } }],
    axes: [{ label: xName }, { label: yName }],
    cursor: { dataIdx: (u, s, idx) => idx },
    hooks: { setCursor: [(u) => { if (u.cursor.idx != null) onHover(order[u.cursor.idx]); }] },
  };
  scatter = new uPlot(opts, [xs, ys], host);
  scatter.over.addEventListener("click", () => {
    if (scatter.cursor.idx != null) onPick(order[scatter.cursor.idx]);
  });
}
