// A sweep in a Web Worker: the library's own sweep, a chunk of cases at a time so that the page
// can show progress; the page stops it by terminating the worker.
import init, { WebSweep } from "./pkg/evsim_web.js";

self.onmessage = async (e) => {
  const { toml, files } = e.data;
  try {
    await init();
    const names = Object.keys(files);
    const sweep = new WebSweep(toml, names, names.map((n) => files[n]));
    const total = sweep.total;
    const valueNames = sweep.value_names();
    const parameters = sweep.parameters;
    self.postMessage({ type: "start", total, names: valueNames, header: sweep.csv_header(), parameters });
    // About a hundred progress steps, each at most 200 cases.
    const chunk = Math.max(1, Math.min(200, Math.ceil(total / 100)));
    for (let s = 0; s < total; s += chunk) {
      const rows = sweep.run(s, s + chunk);
      const values = rows.values();
      self.postMessage({ type: "rows", csv: rows.csv(), values, done: Math.min(total, s + chunk) }, [values.buffer]);
      rows.free();
    }
    sweep.free();
    self.postMessage({ type: "done" });
  } catch (err) {
    self.postMessage({ type: "error", message: err?.message ?? String(err) });
  }
};
