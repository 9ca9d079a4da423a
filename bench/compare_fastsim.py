#!/usr/bin/env python3
"""Time FASTSim 3.1.0 and evsim on the same car and cycle, and compare their energy figures.

Run from anywhere:  python3 bench/compare_fastsim.py

Stage 1 (the interpreter you start it with, standard library only): make bench/.venv if it is
missing, install fastsim==3.1.0 into it from a wheel (never from source), then run this file
again inside that venv with RUST_BACKTRACE removed from the environment.

Stage 2 (inside the venv, `--in-venv`): load FASTSim's shipped 2020 Chevrolet Bolt EV, time 200
runs of it on UDDS, run evsim's equivalent vehicle file (vehicles/chevrolet-bolt-ev-2020.toml,
written by hand, not by this script) through `evsim bench` the same number of times, print both
medians, their ratio, the battery energy per km of both tools on UDDS and HWFET with a
per-component breakdown, and last `speedup: N.Nx`.

See bench/README.md.
"""

from __future__ import annotations

import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

FASTSIM_VERSION = "3.1.0"
RUNS = 200
WARMUP = RUNS // 10  # as `evsim bench` does: 10 % as many untimed runs first
BENCH_DIR = Path(__file__).resolve().parent
REPO = BENCH_DIR.parent
VENV = BENCH_DIR / ".venv"
VEHICLE_FILE = REPO / "vehicles" / "chevrolet-bolt-ev-2020.toml"
EVSIM = REPO / "target" / "release" / "evsim"
# Backtrace capture makes FASTSim (Rust, anyhow errors inside its solver) several times slower.
BACKTRACE_VARS = ("RUST_BACKTRACE", "RUST_LIB_BACKTRACE")


def clean_env() -> dict[str, str]:
    env = dict(os.environ)
    for var in BACKTRACE_VARS:
        env.pop(var, None)
    return env


def venv_python() -> Path:
    return VENV / ("Scripts/python.exe" if os.name == "nt" else "bin/python")


# --------------------------------------------------------------------------------------------
# Stage 1: the venv
# --------------------------------------------------------------------------------------------


def installed_fastsim_version(py: Path) -> str | None:
    probe = "import importlib.metadata as m; print(m.version('fastsim'))"
    r = subprocess.run([str(py), "-c", probe], capture_output=True, text=True, env=clean_env())
    return r.stdout.strip() if r.returncode == 0 else None


def ensure_venv() -> Path:
    py = venv_python()
    if not py.exists():
        print(f"creating {VENV.relative_to(REPO)} with {sys.executable} "
              f"(Python {platform.python_version()})", flush=True)
        r = subprocess.run([sys.executable, "-m", "venv", str(VENV)])
        if r.returncode != 0 or not py.exists():
            sys.exit(f"error: could not create the virtual environment {VENV}")
    if installed_fastsim_version(py) == FASTSIM_VERSION:
        return py
    print(f"installing fastsim=={FASTSIM_VERSION} into {VENV.relative_to(REPO)} ...", flush=True)
    cmd = [str(py), "-m", "pip", "install", "--disable-pip-version-check", "--quiet",
           "--only-binary=:all:", f"fastsim=={FASTSIM_VERSION}"]
    r = subprocess.run(cmd, capture_output=True, text=True, env=clean_env())
    if r.returncode != 0:
        out = (r.stdout + r.stderr).strip()
        tag = f"{platform.system()} {platform.machine()}, CPython {platform.python_version()}"
        if "No matching distribution" in out or "Could not find a version" in out:
            print(f"error: FASTSim {FASTSIM_VERSION} has no wheel for this platform ({tag}); "
                  "nothing was benchmarked. pip said:", file=sys.stderr)
        else:
            print(f"error: installing fastsim=={FASTSIM_VERSION} failed ({tag}). pip said:",
                  file=sys.stderr)
        print("\n".join("  " + line for line in out.splitlines()[-15:]), file=sys.stderr)
        sys.exit(1)
    got = installed_fastsim_version(py)
    if got != FASTSIM_VERSION:
        sys.exit(f"error: expected fastsim {FASTSIM_VERSION} in {VENV}, found {got}")
    return py


def stage1() -> None:
    py = ensure_venv()
    cmd = [str(py), str(Path(__file__).resolve()), "--in-venv"]
    sys.exit(subprocess.run(cmd, env=clean_env()).returncode)


# --------------------------------------------------------------------------------------------
# Stage 2: the benchmark (inside the venv)
# --------------------------------------------------------------------------------------------


def quantiles(xs: list[float]) -> tuple[float, float, float]:
    deciles = statistics.quantiles(xs, n=10)
    return deciles[0], statistics.median(xs), deciles[-1]


def find_bolt(fs) -> str:
    names = [str(n) for n in fs.Vehicle.list_resources()]
    hits = [n for n in names if "bolt" in n.lower() and "2020" in n]
    if not hits:
        sys.exit(f"error: no 2020 Chevrolet Bolt among FASTSim's vehicle resources: {names}")
    return sorted(hits)[0]


def run_once(fs, veh, cyc):
    sd = fs.SimDrive(veh, cyc)
    # 3.1.0 names the whole-cycle solve `run()`; `walk()` is its deprecated alias.
    (sd.run if hasattr(sd, "run") else sd.walk)()
    return sd


def time_fastsim(fs, veh, cyc) -> list[float]:
    """Seconds per run: a new SimDrive each time (not timed), then only its run()."""
    for _ in range(WARMUP):
        run_once(fs, veh, cyc)
    times = []
    for _ in range(RUNS):
        sd = fs.SimDrive(veh, cyc)
        solve = sd.run if hasattr(sd, "run") else sd.walk
        t0 = time.perf_counter_ns()
        solve()
        times.append((time.perf_counter_ns() - t0) * 1e-9)
    return times


def only_value(d: dict, what: str) -> dict:
    """The single variant inside an enum-like dict such as {"BEV": {...}}."""
    if len(d) != 1:
        sys.exit(f"error: expected one variant in FASTSim's {what}, found {list(d)}")
    return next(iter(d.values()))


def fastsim_energy(fs, sd) -> dict:
    """Energies in Wh over the cycle, from FASTSim's states and per-step history."""
    import numpy as np

    d = sd.to_dict()
    veh = d["veh"]
    vs = veh["state"]
    bev = only_value(veh["pt_type"], "pt_type")
    res, em, trans = bev["res"], bev["em"], bev["transmission"]
    wh = 1 / 3600
    hvac_wh = 0.0
    if veh.get("hvac"):
        st = only_value(veh["hvac"], "hvac")["state"]
        hvac_wh = sum(v for k, v in st.items() if k.startswith("energy_aux_for")) * wh
    mech = np.asarray(em["history"]["pwr_mech_prop_out_watts"])
    elec = np.asarray(em["history"]["pwr_elec_prop_in_watts"])
    motoring, regen = mech > 0, mech < 0
    regen_eff = elec[regen] / mech[regen]
    return {
        "distance_km": vs["dist_meters"] / 1000,
        "cyc_met": bool(vs["cyc_met_overall"]),
        "aero": vs["energy_drag_joules"] * wh,
        "rolling": vs["energy_rr_joules"] * wh,
        "driveline": trans["state"]["energy_loss_joules"] * wh,
        "motor": em["state"]["energy_loss_joules"] * wh,
        "battery_loss": res["state"]["energy_loss_joules"] * wh,
        # FASTSim's aux load holds the HVAC's electrical power; shown apart here
        "aux": res["state"]["energy_aux_joules"] * wh - hvac_wh,
        "hvac": hvac_wh,
        "friction_brakes": abs(vs["energy_brake_joules"]) * wh,
        "net_battery": res["state"]["energy_out_chemical_joules"] * wh,
        "regen_shaft": -mech[regen].sum() * wh,  # 1 s steps on both cycles: W·s per step
        "motoring_eff": mech[motoring].sum() / elec[motoring].sum(),
        "regen_eff": elec[regen].sum() / mech[regen].sum(),
        "regen_eff_spread": float(np.ptp(regen_eff)) if regen.any() else 0.0,
        "time_step_s": float(np.median(np.diff(veh["history"]["time_seconds"]))),
    }


def mirrored_motor(fs, veh):
    """FASTSim's Bolt with its motor curve mirrored to negative output powers, so that
    regeneration is looked up at |P|/P_max (FASTSim accepts a grid from -1 to 1)."""
    d = veh.to_dict()
    em = only_value(d["pt_type"], "pt_type")["em"]
    data = em["eff_interp_achieved"]["data"]
    x, y = data["grid"][0]["data"], data["values"]["data"]
    if x[0] != 0.0:
        return None
    xm = [-v for v in x[:0:-1]] + list(x)
    ym = list(y[:0:-1]) + list(y)
    data["grid"][0]["data"], data["grid"][0]["dim"] = xm, [len(xm)]
    data["values"]["data"], data["values"]["dim"] = ym, [len(ym)]
    em["eff_interp_at_max_input"] = None  # rebuilt from the new curve by init
    return fs.Vehicle.from_dict(d)


def ensure_evsim() -> None:
    if EVSIM.exists():
        return
    print("target/release/evsim is missing: cargo build --release ...", flush=True)
    r = subprocess.run(["cargo", "build", "--release"], cwd=REPO, env=clean_env())
    if r.returncode != 0 or not EVSIM.exists():
        sys.exit("error: cargo build --release failed; build evsim and run this again")


def evsim(*args: str) -> subprocess.CompletedProcess:
    r = subprocess.run([str(EVSIM), *args], cwd=REPO, capture_output=True, text=True,
                       env=clean_env())
    if r.returncode != 0:
        sys.exit(f"error: evsim {' '.join(args)} failed ({r.returncode}):\n{r.stderr.strip()}")
    return r


def evsim_bench(cycle: str, *extra: str, vehicle: Path | None = None) -> dict:
    """`evsim bench`'s JSON for a vehicle file (default: the Bolt's) on a cycle, RUNS runs."""
    path = str(vehicle or VEHICLE_FILE.relative_to(REPO))
    out = evsim("bench", "--vehicle", path, "--cycle", cycle, "--runs", str(RUNS), *extra)
    return json.loads(out.stdout)


def evsim_energy(cycle: str, tmp: Path) -> dict:
    """Energies in Wh from `evsim run` (summary.json's ledger; timeseries.csv for the split of
    the motor's energy into motoring and regeneration)."""
    import csv
    import math

    out = tmp / cycle
    evsim("run", "--vehicle", str(VEHICLE_FILE.relative_to(REPO)), "--cycle", cycle,
          "--out", str(out), "--no-plots", "-q")
    s = json.loads((out / "summary.json").read_text())
    led = s["ledger"]
    shaft_pos = elec_pos = shaft_neg = elec_neg = 0.0
    with open(out / "timeseries.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    for prev, row in zip(rows, rows[1:]):
        h = float(row["time_s"]) - float(prev["time_s"])
        shaft = float(row["motor_torque_nm"]) * float(row["motor_speed_rpm"]) * math.pi / 30
        elec = float(row["motor_power_w"])
        if shaft > 0:
            shaft_pos, elec_pos = shaft_pos + shaft * h, elec_pos + elec * h
        elif shaft < 0:
            shaft_neg, elec_neg = shaft_neg + shaft * h, elec_neg + elec * h
    wh = 1 / 3600
    return {
        "distance_km": s["distance_km"],
        "consumption_wh_per_km": s["consumption_wh_per_km"],
        "trace_miss_max_kmh": s["trace_miss_max_kmh"],
        "aero": led["aero_wh"],
        "rolling": led["rolling_wh"],
        "driveline": led["driveline_wh"],
        "motor": led["motor_wh"] + led["motor_magnetic_wh"] + led["inverter_wh"],
        "battery_loss": led["battery_resistive_wh"] + led["battery_rc_stored_wh"],
        "aux": led["aux_wh"],
        "hvac": 0.0,
        "friction_brakes": abs(led["friction_brake_wh"]),
        "net_battery": led["battery_out_wh"] + led["battery_in_wh"],
        "regen_shaft": -shaft_neg * wh,
        "motoring_eff": shaft_pos / elec_pos if elec_pos else float("nan"),
        "regen_eff": elec_neg / shaft_neg if shaft_neg else float("nan"),
    }


COMPONENTS = [
    ("aero", "aerodynamic drag"),
    ("rolling", "rolling resistance"),
    ("driveline", "driveline (gears)"),
    ("motor", "motor + electronics"),
    ("battery_loss", "battery losses"),
    ("aux", "auxiliaries"),
    ("hvac", "HVAC (FASTSim only)"),
    ("friction_brakes", "friction brakes"),
    ("net_battery", "net battery energy"),
]

CAUSES = {
    "aero": "aerodynamic drag: check the air density (FASTSim's drag uses "
            "Air::get_density(None, None), not the density it reports) and C_d·A",
    "rolling": "rolling resistance: FASTSim's g is 9.8 m/s², evsim's 9.80665; check mass and C_rr",
    "driveline": "driveline: both are a constant efficiency; check transmission.eff_interp",
    "battery_loss": "battery: FASTSim's loss is a C-rate × temperature efficiency table, evsim's "
                    "a resistance fitted to it at one open-circuit voltage",
    "aux": "auxiliaries: both a constant load; check pwr_aux_base_watts",
    "hvac": "HVAC: FASTSim's cabin and battery thermal model draws HVAC power that evsim does "
            "not model (it is zero when the ambient is at the 22 °C set point)",
    "friction_brakes": "braking: FASTSim regenerates all braking power within the motor's "
                       "limit; evsim's blend fades regeneration at low speed",
}


def pct(a: float, b: float) -> float:
    return (a / b - 1) * 100


def stage2() -> None:
    if any(v in os.environ for v in BACKTRACE_VARS):
        # Started by hand with --in-venv: start again without them (read once, by Rust).
        os.execve(sys.executable, [sys.executable, *sys.argv], clean_env())
    import warnings

    import fastsim as fs

    warnings.simplefilter("ignore", DeprecationWarning)
    if fs.__version__ != FASTSIM_VERSION:
        sys.exit(f"error: this is fastsim {fs.__version__}, expected {FASTSIM_VERSION}")
    if not VEHICLE_FILE.exists():
        sys.exit(f"error: {VEHICLE_FILE.relative_to(REPO)} is missing; it is written by hand "
                 "(see bench/README.md), not by this script")
    ensure_evsim()

    bolt = find_bolt(fs)
    veh = fs.Vehicle.from_resource(bolt)
    cycles = {name: fs.Cycle.from_resource(f"{name}.csv") for name in ("udds", "hwfet")}
    udds = cycles["udds"]

    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print("FASTSim 3.1.0 vs evsim: 2020 Chevrolet Bolt EV on UDDS and HWFET")
    print(f"  FASTSim vehicle  fastsim.Vehicle.from_resource({bolt!r})")
    print(f"  evsim vehicle    {VEHICLE_FILE.relative_to(REPO)}")
    print(f"  machine          {platform.system()} {platform.machine()}, {os.cpu_count()} CPUs, "
          f"Python {platform.python_version()}, load average {load:.2f} at start")
    print(f"  RUST_BACKTRACE   {os.environ.get('RUST_BACKTRACE', 'unset')}")
    print(flush=True)

    # ---- time ---------------------------------------------------------------------------
    ref = fastsim_energy(fs, run_once(fs, veh, udds))
    fs_times = time_fastsim(fs, veh, udds)
    last = fastsim_energy(fs, run_once(fs, veh, udds))
    if abs(last["net_battery"] - ref["net_battery"]) > 1e-9 * abs(ref["net_battery"]):
        sys.exit("error: FASTSim's result changed between runs; the timing loop reuses state")
    bench = evsim_bench("udds")
    bench_hist = evsim_bench("udds", "--history")
    veh_nohist = fs.Vehicle.from_resource(bolt)
    veh_nohist.set_save_interval(None)
    fs_times_nohist = time_fastsim(fs, veh_nohist, udds)

    f10, fmed, f90 = (t * 1e6 for t in quantiles(fs_times))
    e10, emed, e90 = bench["p10_us"], bench["median_us"], bench["p90_us"]
    ratio = fmed / emed
    fnh = statistics.median(fs_times_nohist) * 1e6
    ehist = bench_hist["median_us"]
    steps = bench["steps"]
    print(f"Time per UDDS run ({steps} steps of 1 s), median of {RUNS} runs after {WARMUP} "
          "untimed warm-up runs")
    print(f"  FASTSim  fastsim.SimDrive(veh, cyc).run()   {fmed:9.1f} µs"
          f"   (p10 {f10:.1f}, p90 {f90:.1f})")
    print(f"  evsim    evsim bench --runs {RUNS}            {emed:9.1f} µs"
          f"   (p10 {e10:.1f}, p90 {e90:.1f})")
    print(f"  ratio    FASTSim / evsim                   {ratio:9.1f}x")
    print("  with the same recording on both sides (for information; not the headline):")
    print(f"    no per-step history: FASTSim set_save_interval(None) {fnh:.1f} µs, "
          f"evsim (default) {emed:.1f} µs: {fnh / emed:.1f}x")
    print(f"    per-step history:    FASTSim (default) {fmed:.1f} µs, evsim --history "
          f"{ehist:.1f} µs: {fmed / ehist:.1f}x")
    print(flush=True)

    # ---- energy -------------------------------------------------------------------------
    fs_e, ev_e, fs_mirror = {}, {}, {}
    veh_mirror = mirrored_motor(fs, veh)
    curve = only_value(veh.to_dict()["pt_type"], "pt_type")["em"]["eff_interp_achieved"]["data"]
    eff_at_zero = dict(zip(curve["grid"][0]["data"], curve["values"]["data"])).get(0.0, -1.0)
    with tempfile.TemporaryDirectory(prefix="evsim-bench-") as tmp:
        for name, cyc in cycles.items():
            fs_e[name] = fastsim_energy(fs, run_once(fs, veh, cyc))
            ev_e[name] = evsim_energy(name, Path(tmp))
            if veh_mirror is not None:
                fs_mirror[name] = fastsim_energy(fs, run_once(fs, veh_mirror, cyc))
    for name in cycles:
        if not fs_e[name]["cyc_met"] or ev_e[name]["trace_miss_max_kmh"] > 0.1:
            print(f"  note: {name.upper()}: a tool missed the speed trace")
        if abs(fs_e[name]["time_step_s"] - 1.0) > 1e-9:
            print(f"  note: {name.upper()}: FASTSim's time step is not 1 s")

    per_km = {}
    print("Battery energy per km (net chemical energy out of the battery ÷ distance driven)")
    print("  cycle      FASTSim      evsim   difference (evsim vs FASTSim)")
    for name in cycles:
        f = fs_e[name]["net_battery"] / fs_e[name]["distance_km"]
        e = ev_e[name]["net_battery"] / ev_e[name]["distance_km"]
        per_km[name] = (f, e)
        print(f"  {name.upper():6} {f:8.2f} Wh/km {e:8.2f} Wh/km   {pct(e, f):+6.1f} %")
    print()

    print("Where the energy goes, Wh over the cycle")
    for name in cycles:
        f, e = fs_e[name], ev_e[name]
        print(f"  {name.upper()}  (distance {f['distance_km']:.3f} km FASTSim, "
              f"{e['distance_km']:.3f} km evsim)      FASTSim      evsim   evsim − FASTSim")
        for key, label in COMPONENTS:
            if key == "hvac":
                print(f"    {label:24} {f[key]:10.1f} {'-':>10}")
                continue
            print(f"    {label:24} {f[key]:10.1f} {e[key]:10.1f} {e[key] - f[key]:+10.1f}")
        print(f"    {'shaft energy regenerated':24} {f['regen_shaft']:10.1f} "
              f"{e['regen_shaft']:10.1f} {e['regen_shaft'] - f['regen_shaft']:+10.1f}")
        print(f"    motor efficiency, motoring  {f['motoring_eff'] * 100:6.2f} %   "
              f"{e['motoring_eff'] * 100:6.2f} %   (energy-weighted)")
        spread = "   (FASTSim's: the same at every step)" if f["regen_eff_spread"] < 1e-9 else ""
        print(f"    motor efficiency, regen     {f['regen_eff'] * 100:6.2f} %   "
              f"{e['regen_eff'] * 100:6.2f} %{spread}")
    print()

    print("Differences")
    for name in cycles:
        f_km, e_km = per_km[name]
        d = pct(e_km, f_km)
        f, e = fs_e[name], ev_e[name]
        gaps = {k: e[k] - f[k] for k, _ in COMPONENTS if k != "net_battery"}
        worst = max(gaps, key=lambda k: abs(gaps[k]))
        size = "large (> 5 %)" if abs(d) > 5 else "within 5 %"
        print(f"  {name.upper()}: evsim {d:+.1f} % ({size}); largest component gap: "
              f"{dict(COMPONENTS)[worst]}, {gaps[worst]:+.1f} Wh of "
              f"{e['net_battery'] - f['net_battery']:+.1f} Wh.")
        if worst == "motor":
            print(f"    FASTSim converts regenerated shaft power at {f['regen_eff'] * 100:.2f} %"
                  + (" at every step" if f["regen_eff_spread"] < 1e-9 else "")
                  + f", evsim at {e['regen_eff'] * 100:.1f} % (same curve, looked up at |P|);")
            pinned = f["regen_eff_spread"] < 1e-9 and abs(f["regen_eff"] - eff_at_zero) < 1e-9
            if pinned:
                print(f"    that is the curve's value at zero power ({eff_at_zero * 100:.2f} %): "
                      "FASTSim 3.1.0 looks regeneration up at max(P/P_max, 0) = 0.")
            motoring = (f"    Motoring agrees: {f['motoring_eff'] * 100:.2f} % FASTSim, "
                        f"{e['motoring_eff'] * 100:.2f} % evsim.")
            print(motoring)
            if name in fs_mirror:
                m = fs_mirror[name]
                m_km = m["net_battery"] / m["distance_km"]
                print(f"    Check: FASTSim with the curve mirrored to negative powers (regen at "
                      f"|P|) gives {m_km:.2f} Wh/km; evsim is {pct(e_km, m_km):+.2f} % from that.")
        elif abs(d) > 5 or abs(gaps[worst]) > 0.01 * abs(f["net_battery"]):
            print(f"    likely cause: {CAUSES[worst]}")

    print(f"speedup: {ratio:.1f}x")


if __name__ == "__main__":
    if "--in-venv" in sys.argv[1:]:
        stage2()
    else:
        stage1()
