// The page tested in a real browser (Debian's chromium, headless, driven by playwright-core):
// it loads from `evsim serve` in under 2 s with no request beyond its own host; every shipped
// vehicle's summary on UDDS, HWFET and US06 equals the command line's to 1e-9; a key out of
// range, a malformed vehicle file and a cycle with a gap are refused with the library's own
// message beside the field; two runs overlay; a 100-case sweep's results.csv equals
// `evsim sweep`'s; another sweep is cancelled; the timings go to web/test-results/timings.json
// beside the native figures, and a screenshot to web/test-results/page.png.
//
// node web/test/browser.mjs   (after web/build.sh; EVSIM_BIN names the evsim binary)
import { chromium } from "playwright-core";
import { spawn, execFileSync } from "node:child_process";
import { mkdtempSync, readFileSync, writeFileSync, mkdirSync, readdirSync, existsSync } from "node:fs";
import { tmpdir } from "node:os";
import { join, dirname } from "node:path";
import { fileURLToPath } from "node:url";
import assert from "node:assert/strict";
import { createInterface } from "node:readline";

const root = join(dirname(fileURLToPath(import.meta.url)), "..", "..");
const evsimBin = process.env.EVSIM_BIN ?? join(root, "target", "release", "evsim");
const results = join(root, "web", "test-results");
mkdirSync(results, { recursive: true });
const scratch = mkdtempSync(join(tmpdir(), "evsim-web-"));
const cli = (...args) => execFileSync(evsimBin, args, { cwd: root, encoding: "utf8", stdio: ["ignore", "pipe", "pipe"] });
const cliError = (...args) => {
  try { cli(...args); } catch (e) { return e.stderr; }
  throw new Error(`evsim ${args.join(" ")} did not fail`);
};

// ---- the server ----
const server = spawn(evsimBin, ["serve", join(root, "web", "dist"), "--port", "0"], { cwd: root });
const url = await new Promise((resolve, reject) => {
  server.on("error", reject);
  server.on("exit", (code) => reject(new Error(`evsim serve exited with ${code}`)));
  createInterface({ input: server.stdout }).on("line", (line) => {
    const m = line.match(/(http:\/\/\S+)/);
    if (m) resolve(m[1]);
  });
});
const host = new URL(url).host;

const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM ?? "/usr/bin/chromium",
  args: ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync"],
});
let failures = 0;
const checks = [];
async function check(name, f) {
  const t = Date.now();
  try {
    await f();
    checks.push(`ok   ${name} (${Date.now() - t} ms)`);
  } catch (e) {
    failures++;
    checks.push(`FAIL ${name}: ${e.stack ?? e}`);
  }
  console.log(checks[checks.length - 1]);
}

const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
const consoleErrors = [];
const foreign = [];
page.on("console", (m) => { if (m.type() === "error") consoleErrors.push(m.text()); });
page.on("pageerror", (e) => consoleErrors.push(e.message));
page.on("request", (r) => { const u = new URL(r.url()); if (!["blob:", "data:"].includes(u.protocol) && u.host !== host) foreign.push(r.url()); });
// Nothing but the page's own host is reachable.
await page.route((u) => !["blob:", "data:"].includes(u.protocol) && u.host !== host, (r) => r.abort());

const timings = {};
await check("the page loads in under 2 s, from its own host alone", async () => {
  const t0 = Date.now();
  await page.goto(url);
  await page.waitForFunction(() => window.evsimPage?.ready, null, { timeout: 10000 });
  timings.load_ms = Date.now() - t0;
  assert.ok(timings.load_ms < 2000, `loaded in ${timings.load_ms} ms`);
  assert.deepEqual(foreign, []);
  const wasm = readdirSync(join(root, "web", "dist", "pkg")).find((f) => f.endsWith(".wasm"));
  timings.wasm_bytes = readFileSync(join(root, "web", "dist", "pkg", wasm)).length;
  assert.ok(timings.wasm_bytes < 3e6, `${timings.wasm_bytes} bytes of WebAssembly`);
});

/** Every number in `a` equals `b`'s to 1e-9 (relative, absolute below 1), keys alike. */
function close(a, b, path = "") {
  if (typeof a === "number" && typeof b === "number") {
    assert.ok(Math.abs(a - b) <= 1e-9 * Math.max(1, Math.abs(a), Math.abs(b)), `${path}: ${a} against ${b}`);
  } else if (a && typeof a === "object") {
    assert.deepEqual(Object.keys(a), Object.keys(b), `${path}: keys`);
    for (const k of Object.keys(a)) close(a[k], b[k], `${path}.${k}`);
  } else {
    assert.deepEqual(a, b, path);
  }
}
/** The same CSV: the header alike, every number to 1e-9. Not byte for byte: a thermal run's
 *  exp and ln are Rust's libm in WebAssembly and glibc's natively, which may differ in the last
 *  digit. */
function sameCsv(a, b, what) {
  const rows = (t) => t.trim().split("\n").map((l) => l.split(","));
  const [ra, rb] = [rows(a), rows(b)];
  assert.deepEqual(ra[0], rb[0], `${what}: header`);
  assert.equal(ra.length, rb.length, `${what}: rows`);
  for (let i = 1; i < ra.length; i++) close(ra[i].map(Number), rb[i].map(Number), `${what} line ${i + 1}`);
}
const withoutRunContext = (s) => { const { inputs, ...rest } = s; return [rest, inputs?.resolved]; };

/** The page's run of a shipped vehicle, picked and run through the page's own controls: the
 *  text of its summary.json, timeseries.csv and thermal.csv (null without one). */
const pageRun = (file, cycle, { mode = "backward", ambient = "" } = {}) => page.evaluate(
  async ([file, cycle, mode, ambient]) => {
    const api = window.evsimPage.api;
    const pick = document.getElementById("cycle-pick");
    pick.value = cycle;
    pick.dispatchEvent(new Event("change"));
    await api.pickVehicle(`shipped:${file}`);
    document.getElementById("mode").value = mode;
    document.getElementById("ambient").value = ambient;
    const run = api.runNow();
    document.getElementById("mode").value = "backward";
    document.getElementById("ambient").value = "";
    if (!run) throw new Error(`${file}: ${document.getElementById("run-error").textContent}`);
    return { summary: run.summaryText, timeseries: run.csv, thermal: run.thermalCsv ?? null };
  }, [file, cycle, mode, ambient]);

/** `evsim run` of the same vehicle and cycle with `args`: the folder it wrote. */
function cliRun(file, cycle, ...args) {
  const out = join(scratch, [file, cycle, ...args].join("_"));
  cli("run", "--vehicle", `vehicles/${file}`, "--cycle", cycle, ...args, "--out", out, "-q", "--no-plots");
  return out;
}

/** The page's run is the command line's: the summary's numbers to 1e-9, its resolved keys
 *  alike; with `files`, the time series and thermal CSV too. */
function sameRun(web, out, what, files = false) {
  const native = JSON.parse(readFileSync(join(out, "summary.json"), "utf8"));
  const [a, ra] = withoutRunContext(JSON.parse(web.summary)), [b, rb] = withoutRunContext(native);
  close(a, b, what);
  assert.deepEqual(ra, rb, `${what}: the resolved keys`);
  assert.equal(JSON.parse(web.summary).inputs.ambient_c, native.inputs.ambient_c, `${what}: ambient`);
  if (!files) return;
  sameCsv(web.timeseries, readFileSync(join(out, "timeseries.csv"), "utf8"), `${what} timeseries.csv`);
  const thermal = join(out, "thermal.csv");
  assert.equal(web.thermal == null, !existsSync(thermal), `${what}: thermal.csv written by both or neither`);
  if (web.thermal != null) sameCsv(web.thermal, readFileSync(thermal, "utf8"), `${what} thermal.csv`);
}

const shipped = JSON.parse(readFileSync(join(root, "web", "dist", "vehicles", "index.json"), "utf8"));
for (const cycle of ["udds", "hwfet", "us06", "ftp75"]) {
  await check(`every shipped vehicle's ${cycle} summary equals the command line's to 1e-9`, async () => {
    for (const v of shipped) sameRun(await pageRun(v.file, cycle), cliRun(v.file, cycle), `${v.file} ${cycle}`);
  });
}

await check("cold runs (a pack's thermal model, an engine's warm-up) equal the command line's", async () => {
  for (const [file, cycle] of [["chevrolet-bolt-ev-2020.toml", "udds"], ["toyota-camry-le-2.5-8at-2022.toml", "ftp75"]]) {
    const web = await pageRun(file, cycle, { ambient: "-7" });
    sameRun(web, cliRun(file, cycle, "--ambient-c", "-7"), `${file} ${cycle} at -7 °C`, true);
  }
});

await check("a forward run equals the command line's", async () => {
  const file = "tesla-model-3-lr-awd-2022.toml";
  const web = await pageRun(file, "us06", { mode: "forward" });
  sameRun(web, cliRun(file, "us06", "--mode", "forward"), "forward us06", true);
});

await check("a UDDS run of the Model 3 in the page against the native run", async () => {
  // The browser's clock is coarse (0.1 ms): each page sample times 20 runs. Both sides record
  // the full history, as `evsim bench --history` does. Five rounds, page and native in turn;
  // the ratio is the median of the rounds' ratios (the machine is shared and noisy).
  const pageMedian = () => page.evaluate(async () => {
    const { api, evsim } = window.evsimPage;
    await api.pickVehicle("shipped:tesla-model-3-lr-awd-2022.toml");
    const v = window.evsimPage.state.vehicle;
    const c = evsim.WebCycle.builtin("udds");
    const samples = [];
    for (let k = 0; k < 15; k++) {
      const t0 = performance.now();
      for (let i = 0; i < 20; i++) evsim.run(v, c, "backward", 0.1, 1, undefined).free();
      samples.push((performance.now() - t0) / 20);
    }
    c.free();
    samples.sort((a, b) => a - b);
    return 1000 * samples[Math.floor(samples.length / 2)];
  });
  const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
  const rounds = [];
  for (let r = 0; r < 5; r++) {
    const pageUs = await pageMedian();
    const bench = JSON.parse(cli("bench", "--vehicle", "vehicles/tesla-model-3-lr-awd-2022.toml", "--cycle", "udds", "--runs", "300", "--history"));
    rounds.push({ page_us: pageUs, native_us: bench.median_us, ratio: pageUs / bench.median_us });
  }
  timings.udds_run_rounds = rounds;
  timings.page_udds_run_median_us = median(rounds.map((r) => r.page_us));
  timings.native_udds_run_median_us = median(rounds.map((r) => r.native_us));
  timings.page_over_native_median = median(rounds.map((r) => r.ratio));
});

await check("a key out of range is refused beside its field with the command line's message", async () => {
  const input = page.locator('#key-editor input[name="body.mass_kg"]');
  await page.locator("#keys").evaluate((d) => { d.open = true; });
  await input.fill("-5");
  await input.dispatchEvent("change");
  const shown = await page.locator('#key-editor tr[data-key="body.mass_kg"] .field-error').textContent();
  const native = cliError("run", "--vehicle", "vehicles/tesla-model-3-lr-awd-2022.toml", "--set", "body.mass_kg=-5", "--cycle", "udds", "--out", join(scratch, "bad"), "-q");
  assert.ok(shown.length > 20, `shown: ${shown}`);
  assert.ok(native.includes(shown), `the page says\n  ${shown}\nthe command line\n  ${native}`);
  // The vehicle is unchanged and a legal value is taken.
  await input.fill("2000");
  await input.dispatchEvent("change");
  assert.equal(await page.locator('#key-editor tr[data-key="body.mass_kg"] .field-error').textContent(), "");
  assert.match(page.url(), /set=body\.mass_kg%3D2000/);
});

await check("the URL holds the vehicle, its edits and the cycle", async () => {
  const shared = page.url();
  const other = await browser.newPage();
  await other.goto(shared);
  await other.waitForFunction(() => window.evsimPage?.ready);
  const cycleShown = await page.evaluate(() => window.evsimPage.state.cycleSource.name);
  const [mass, cycle] = await other.evaluate(() => [
    document.querySelector('#key-editor input[name="body.mass_kg"]').value,
    window.evsimPage.state.cycleSource.name]);
  assert.equal(mass, "2000");
  assert.equal(cycle, cycleShown);
  // A link to a vehicle the page does not have says so and opens the first.
  await other.goto(`${url}#v=shipped:no-such-car.toml&c=udds`);
  await other.reload();
  await other.waitForFunction(() => window.evsimPage?.ready);
  assert.match(await other.textContent("#vehicle-error"), /no-such-car\.toml: .*404.*opened shipped:/);
  await other.close();
});

await check("a malformed vehicle file and a cycle with a gap show the library's message", async () => {
  const bad = join(scratch, "broken.toml");
  writeFileSync(bad, "name = \"x\"\n[body\nmass_kg = 1500\n");
  await page.setInputFiles("#vehicle-upload", bad);
  await page.waitForFunction(() => document.getElementById("vehicle-error").textContent !== "");
  const vehicleError = await page.textContent("#vehicle-error");
  assert.ok(cliError("run", "--vehicle", bad, "--cycle", "udds", "--out", join(scratch, "b1"), "-q").includes(vehicleError.split("\n")[0]), vehicleError);
  const gap = join(scratch, "gap.csv");
  writeFileSync(gap, "time_s,speed_kmh\n0,0\n1,5\n2,\n3,10\n");
  await page.setInputFiles("#cycle-upload", gap);
  await page.waitForFunction(() => document.getElementById("cycle-error").textContent !== "");
  const cycleError = await page.textContent("#cycle-error");
  assert.match(cycleError, /line 4/);
  assert.ok(cliError("run", "--vehicle", "vehicles/tesla-model-3-lr-awd-2022.toml", "--cycle", gap, "--out", join(scratch, "b2"), "-q").includes(cycleError.split("\n")[0].replace(/^gap\.csv/, "")), cycleError);
});

await check("two runs overlay, with their differences", async () => {
  await page.evaluate(async () => {
    const api = window.evsimPage.api;
    document.getElementById("clear-runs").click();
    document.getElementById("cycle-pick").value = "udds";
    document.getElementById("cycle-pick").dispatchEvent(new Event("change"));
    await api.pickVehicle("shipped:tesla-model-3-lr-awd-2022.toml");
    document.getElementById("run").click();
    await api.pickVehicle("shipped:chevrolet-bolt-ev-2020.toml");
    document.getElementById("run").click();
  });
  assert.equal(await page.locator("#summary tr").first().locator("th").count(), 4);
  const diff = await page.locator('#summary tr[data-figure="consumption_wh_per_mi"] td').last().textContent();
  assert.match(diff, /%\)$/);
  const series = await page.locator("#plot-speed .u-legend .u-series").count();
  assert.equal(series, 5, "time and two series of two runs");
});

const sweepTo = async (stop, step) => page.evaluate(([stop, step]) => {
  const row = document.querySelector(".sweep-key");
  row.querySelector(".sweep-key-name").value = "body.mass_kg";
  row.querySelector(".sweep-start").value = "1500";
  row.querySelector(".sweep-stop").value = String(stop);
  row.querySelector(".sweep-step").value = String(step);
  row.dispatchEvent(new Event("change"));
  document.getElementById("sweep-cycle").value = "udds";
  document.getElementById("sweep-cycle").dispatchEvent(new Event("change"));
  document.getElementById("sweep-run").click();
}, [stop, step]);

await check("a 100-case sweep gives the results.csv of evsim sweep", async () => {
  await page.evaluate(() => window.evsimPage.api.pickVehicle("shipped:tesla-model-3-lr-awd-2022.toml"));
  await sweepTo(2490, 10);
  await page.waitForFunction(() => window.evsimPage.sweep?.status === "done", null, { timeout: 60000 });
  const csv = await page.evaluate(async () => (await fetch(document.getElementById("dl-sweep").href)).text());
  const dir = join(scratch, "sweep");
  mkdirSync(dir);
  writeFileSync(join(dir, "vehicle.toml"), readFileSync(join(root, "vehicles", "tesla-model-3-lr-awd-2022.toml")));
  writeFileSync(join(dir, "sweep.toml"), await page.textContent("#sweep-toml"));
  cli("sweep", join(dir, "sweep.toml"), "--out", join(dir, "out"), "-q", "--no-plots");
  assert.equal(csv, readFileSync(join(dir, "out", "results.csv"), "utf8"));
  assert.equal(csv.trim().split("\n").length, 101);
  // Hovering a point names its case; clicking it opens its run.
  await page.locator("#sweep-plot .u-over").scrollIntoViewIfNeeded();
  const box = await page.locator("#sweep-plot .u-over").boundingBox();
  await page.mouse.move(box.x + 5, box.y + 5);
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2, { steps: 5 });
  assert.match(await page.textContent("#sweep-hover"), /^case \d+: body\.mass_kg = /);
  const before = await page.evaluate(() => window.evsimPage.state.runs.length);
  await page.mouse.click(box.x + box.width / 2, box.y + box.height / 2);
  const after = await page.evaluate(() => window.evsimPage.state.runs.map((r) => r.label));
  assert.ok(after.length > before || after.length === 6);
  assert.match(after[after.length - 1], /^case \d+$/);
});

await check("a 1,000-case sweep finishes with its progress bar moving", async () => {
  await sweepTo(2499, 1);
  await page.waitForFunction(() => window.evsimPage.sweep?.status === "done", null, { timeout: 120000 });
  const info = await page.evaluate(() => window.evsimPage.sweep);
  assert.equal(info.total, 1000);
  assert.ok(new Set(info.progress).size >= 50, `${info.progress.length} progress steps`);
  timings.page_sweep_1000_s = info.seconds;
  timings.page_sweep_runs_per_s = 1000 / info.seconds;
  // The same sweep natively, on one thread (as the page's worker) and on all of them; the
  // wall time of the command, its start and its results file included.
  const dir = join(scratch, "sweep-1000");
  mkdirSync(dir);
  writeFileSync(join(dir, "vehicle.toml"), readFileSync(join(root, "vehicles", "tesla-model-3-lr-awd-2022.toml")));
  writeFileSync(join(dir, "sweep.toml"), await page.textContent("#sweep-toml"));
  for (const [name, threads] of [["native_sweep_1000_one_thread_s", "1"], ["native_sweep_1000_all_threads_s", ""]]) {
    const t0 = performance.now();
    execFileSync(evsimBin, ["sweep", join(dir, "sweep.toml"), "--out", join(dir, `out-${name}`), "-q", "--no-plots"],
      { env: { ...process.env, ...(threads ? { RAYON_NUM_THREADS: threads } : {}) } });
    timings[name] = (performance.now() - t0) / 1000;
  }
});

await check("a sweep can be cancelled", async () => {
  await sweepTo(11499, 1);
  await page.waitForFunction(() => window.evsimPage.sweep?.done > 0, null, { timeout: 60000 });
  await page.click("#sweep-cancel");
  const info = await page.evaluate(() => window.evsimPage.sweep);
  assert.equal(info.status, "cancelled");
  assert.ok(info.done < info.total);
  assert.equal(await page.isDisabled("#sweep-run"), false);
  await page.waitForTimeout(300);
  assert.equal(await page.evaluate(() => window.evsimPage.sweep.done), info.done, "no rows after the cancel");
});

await check("no console error, no request beyond the page's host", async () => {
  assert.deepEqual(consoleErrors, []);
  assert.deepEqual(foreign, []);
  assert.deepEqual(await page.evaluate(() => window.evsimPage.errors), []);
});

await page.evaluate(async () => {
  document.getElementById("clear-runs").click();
  await window.evsimPage.api.pickVehicle("shipped:tesla-model-3-lr-awd-2022.toml");
  document.getElementById("run").click();
  await window.evsimPage.api.pickVehicle("shipped:chevrolet-bolt-ev-2020.toml");
  document.getElementById("run").click();
});
await page.locator("#keys").evaluate((d) => { d.open = false; });
await page.setViewportSize({ width: 1280, height: 1500 });
await page.locator("#vehicle-section").scrollIntoViewIfNeeded();
await page.screenshot({ path: join(results, "page.png") });
writeFileSync(join(results, "timings.json"), JSON.stringify(timings, null, 1) + "\n");
console.log(JSON.stringify(timings));
await browser.close();
server.kill();
console.log(failures ? `${failures} check(s) failed` : `all ${checks.length} checks passed`);
process.exit(failures ? 1 : 0);
