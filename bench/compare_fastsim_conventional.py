#!/usr/bin/env python3
"""evsim's conventional drive (engine and stepped gearbox) against FASTSim 3.1.0 on FASTSim's
shipped conventional cars: fuel economy on UDDS and HWFET, and the time of one UDDS run.

Run from anywhere:  python3 bench/compare_fastsim_conventional.py

Stage 1 (standard library only): compare_fastsim.py's bench/.venv, made there on first use with
fastsim==3.1.0 from a wheel; then this file again inside it, RUST_BACKTRACE removed.

Stage 2 (inside the venv, `--in-venv`): every vehicle resource of FASTSim's whose powertrain is
conventional (`pt_type` Conv) is converted to an evsim vehicle file in a temporary folder (not
the repository) and run in both tools on UDDS and HWFET, and in evsim on the FTP-75; then the
first of them (the 2012 Ford Fusion in 3.1.0) is timed on UDDS, 200 runs in each tool after 20
warm-up runs, side by side (and, for information, with the same per-step recording on both
sides), and last `speedup: N.Nx` is printed.

FASTSim 3.1.0 ships UDDS and HWFET but no FTP-75 cycle, so the timing is of UDDS; evsim has both
built in. Neither tool starts the engine cold on UDDS and HWFET, except FASTSim's `_thrml`
variant, whose engine starts at 22 °C and warms up; evsim's starts cold on the FTP-75 (soaked at
23.9 °C, its warm-up model) and warm on the others.

What the conversion takes from FASTSim (every key in the file it writes says its source):
- body: mass_kg = the vehicle's `mass_kilograms` (FASTSim's test mass, cargo included);
  rotating_inertia_kg_m2 = `wheel_inertia_kilogram_square_meters` (per wheel) × `num_wheels`;
  the tyres' friction coefficient and the driven axle's weight fraction.
- road load as coastdown terms: A = m·g·C_rr with FASTSim's g (9.8 m/s²), B = 0,
  C = ½·ρ·C_d·A_f with ρ = `fastsim.Air.get_density(None, None)` (1.17285 kg/m³), the density
  FASTSim's drag uses (its state reports 1.2).
- wheel radius; the engine's rated power (`fc.pwr_out_max_watts`); FASTSim's one transmission
  efficiency (engine to wheels) as the gearbox's, the final drive then 1.0; the accessories'
  `pwr_aux_base_watts` with the alternator's efficiency `alt_eff`; the tank's volume from
  `fs.energy_capacity_joules` over evsim's gasoline (31.9 MJ/L).

Assumed, because FASTSim's engine is an efficiency over the fraction of its peak power, with no
speed, size or gears (generic values, not fitted to FASTSim or to any car):
- displacement: the rated power at 55 kW per litre, a naturally aspirated gasoline engine's
  typical specific power; technology "direct_injection" (evsim's default, fitted on the EPA
  list's training makers, whose peak BMEP over the displacement gives the peak torque); rated speed 6,000 rpm; evsim's default idle
  (700 rpm) and top speed (5 % above the rated speed).
- gearbox: 6 speeds for model years before 2015, 8 from 2015 on; the ratios a geometric series
  from the top gear (0.75 with 6 speeds, 0.67 with 8) to first at a spread of 6.0 (6 speeds)
  or 7.5 (8 speeds); the final drive chosen so that top gear turns the engine at a typical
  N/V of 30 rpm/mph (6 speeds) or 25 rpm/mph (8 speeds) at FASTSim's wheel radius; evsim's
  default shift schedule, launch and brakes; gasoline, evsim's Tier 2 certification fuel.

Not converted, because evsim has no such model (each car's line in the output says which it
uses): FASTSim's engine efficiency curve and idle fuel floor (`pwr_idle_fuel_watts`), its
start-stop (`pt_cntrl` StartStop), its deceleration fuel cut-off switch (`dfco_cntrl`: with it
off FASTSim fuels the engine while braking; evsim always cuts the fuel when braking), its power
ramp (`pwr_out_max_init_watts`, `pwr_ramp_lag_seconds`), and the `_thrml` file's engine, cabin
and HVAC thermal models.

FASTSim 3.1.0's vehicle files carry no validation or label figures (FASTSim 2's database had
val_udds_mpgge and val_hwy_mpgge; the 3.1.0 files have `doc: ~` and no such keys), and its
resources hold no EPA test data: there is no validation column. See bench/README.md.
"""

from __future__ import annotations

import csv
import json
import math
import os
import platform
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import compare_fastsim as cf  # noqa: E402  (the venv, the evsim binary, the timing loop)

CYCLES = ("udds", "hwfet")  # the cycles FASTSim 3.1.0 ships (Cycle.list_resources())
TIMED_CYCLE = "udds"  # FASTSim 3.1.0 has no FTP-75 resource
FASTSIM_G = 9.8  # m/s², FASTSim's gravity (its rolling resistance uses it)
FASTSIM_KWH_PER_GALLON = 33.7  # FASTSim's gallon of gasoline equivalent (its lab mpgge)
# evsim's certification gasoline (crates/evsim/src/powertrain/conventional/fuel.rs): 18,450
# BTU/lb (the EPA's Tier 2 fuel, 40 CFR 600.113-12) at 0.7430 kg/L.
EVSIM_GASOLINE_J_PER_L = 18_450.0 * 1055.056 / 0.453_592_37 * 0.7430
L_PER_US_GALLON = 3.785_411_784
M_PER_MILE = 1609.344
# Assumptions where FASTSim has no value (the docstring gives their grounds).
SPECIFIC_POWER_KW_PER_L = 55.0
RATED_SPEED_RPM = 6000.0
TECHNOLOGY = "direct_injection"
FIRST_YEAR_OF_8_SPEEDS = 2015
GEARBOXES = {  # gears: (top gear ratio, spread first/top, N/V in top gear, rpm/mph)
    6: (0.75, 6.0, 30.0),
    8: (0.67, 7.5, 25.0),
}


def conventional_resources(fs) -> list[str]:
    """FASTSim's vehicle resources whose powertrain is conventional, in its listing's order."""
    names = []
    for name in map(str, fs.Vehicle.list_resources()):
        if "Conv" in fs.Vehicle.from_resource(name).to_dict()["pt_type"]:
            names.append(name)
    if not names:
        sys.exit("error: FASTSim lists no conventional vehicle among its resources")
    return names


def gearbox(year: int, wheel_radius_m: float) -> tuple[list[float], float, float]:
    """The assumed gear ratios, final drive and top-gear N/V for a car of this model year."""
    gears = 8 if year >= FIRST_YEAR_OF_8_SPEEDS else 6
    top, spread, n_per_v = GEARBOXES[gears]
    ratios = [top * spread ** ((gears - 1 - i) / (gears - 1)) for i in range(gears)]
    wheel_rpm_per_mph = M_PER_MILE / 60 / (2 * math.pi * wheel_radius_m)
    final_drive = n_per_v / wheel_rpm_per_mph / top
    return ratios, final_drive, n_per_v


def convert(fs, resource: str) -> tuple[str, dict]:
    """An evsim vehicle file (TOML text) for a FASTSim conventional vehicle resource, and the
    figures shown beside the results (gears, displacement, N/V, what evsim does not model)."""
    d = fs.Vehicle.from_resource(resource).to_dict()
    conv, ch = d["pt_type"]["Conv"], d["chassis"]
    fc = conv["fc"]
    mass = d["mass_kilograms"]
    rho = fs.Air.get_density(None, None)
    power_kw = fc["pwr_out_max_watts"] / 1000
    displacement = power_kw / SPECIFIC_POWER_KW_PER_L
    year = int(d["year"])
    ratios, final_drive, n_per_v = gearbox(year, ch["wheel_radius_meters"])
    trans_eff = conv["transmission"]["eff_interp"]
    if not isinstance(trans_eff, float):
        sys.exit(f"error: {resource}: a transmission efficiency that varies ({trans_eff!r}); "
                 "this conversion takes a constant one")
    tank_l = conv["fs"]["energy_capacity_joules"] / EVSIM_GASOLINE_J_PER_L
    inertia = ch["wheel_inertia_kilogram_square_meters"] * ch["num_wheels"]
    drag = 0.5 * rho * ch["drag_coef"] * ch["frontal_area_square_meters"]
    ratio_list = ", ".join(f"{r:.4f}" for r in ratios)
    toml = f"""\
# {d["name"]}: converted from FASTSim {fs.__version__}'s {resource} by
# bench/compare_fastsim_conventional.py (its docstring gives each assumption's grounds).
powertrain = "conventional"
name = "{d["name"]} (FASTSim {resource})"

[body]
mass_kg = {mass!r}  # FASTSim mass_kilograms
rotating_inertia_kg_m2 = {inertia!r}  # FASTSim wheel_inertia × num_wheels
tyre_friction_coefficient = {ch["wheel_fric_coef"]!r}  # FASTSim wheel_fric_coef
driven_axle_weight_fraction = {ch["drive_axle_weight_frac"]!r}  # FASTSim drive_axle_weight_frac

[road_load]
a_n = {mass * FASTSIM_G * ch["wheel_rr_coef"]!r}  # mass × FASTSim's g 9.8 × wheel_rr_coef
b_n_per_mps = 0.0  # FASTSim has no term in speed
c_n_per_mps2 = {drag!r}  # ½ × Air.get_density(None, None) {rho:.5f} × drag_coef × frontal_area

[driveline]
gear_ratio = {final_drive!r}  # assumed: top gear at N/V {n_per_v:g} rpm/mph
wheel_radius_m = {ch["wheel_radius_meters"]!r}  # FASTSim wheel_radius_meters
efficiency = 1.0  # FASTSim's one transmission efficiency is the gearbox's below

[engine]
displacement_l = {displacement!r}  # assumed: rated power at {SPECIFIC_POWER_KW_PER_L:g} kW/L
rated_power_kw = {power_kw!r}  # FASTSim fc.pwr_out_max_watts
rated_speed_rpm = {RATED_SPEED_RPM!r}  # assumed
technology = "{TECHNOLOGY}"  # assumed (evsim's default); peak torque, idle, top speed its defaults
alternator_efficiency = {conv["alt_eff"]!r}  # FASTSim alt_eff

[transmission]
ratios = [{ratio_list}]  # assumed: {len(ratios)} speeds, geometric
efficiency = {trans_eff!r}  # FASTSim transmission.eff_interp (engine to wheels)

[fuel]
kind = "gasoline"  # assumed: evsim's Tier 2 certification gasoline
tank_l = {tank_l!r}  # FASTSim fs.energy_capacity_joules ÷ evsim's gasoline, J/L

[aux]
power_w = {d["pwr_aux_base_watts"]!r}  # FASTSim pwr_aux_base_watts
"""
    lacks = []
    if fc.get("pwr_idle_fuel_watts"):
        lacks.append(f"an idle fuel floor of {fc['pwr_idle_fuel_watts'] / 1000:g} kW")
    if "StartStop" in (conv["pt_cntrl"] if isinstance(conv["pt_cntrl"], dict) else {}):
        lacks.append("start-stop")
    if not conv["dfco_cntrl"]["dfco_enabled"]:
        lacks.append("fuel while braking (no cut-off)")
    if fc.get("thrml") not in (None, "None"):
        lacks.append("engine warm-up from 22 °C on UDDS and HWFET")
    info = {
        "name": d["name"],
        "gears": len(ratios),
        "displacement_l": displacement,
        "n_per_v": n_per_v,
        "power_kw": power_kw,
        "lacks": lacks,
    }
    return toml, info


def fastsim_run(fs, veh, cyc) -> dict:
    """FASTSim's fuel, engine work and road load over a cycle, in Wh."""
    d = cf.run_once(fs, veh, cyc).to_dict()["veh"]
    st = d["state"]
    fc = d["pt_type"]["Conv"]["fc"]
    h = fc["history"]
    t = d["history"]["time_seconds"]
    wh = 1 / 3600
    idle = sum(f * (t1 - t0) for f, p, t0, t1 in zip(
        h["pwr_fuel_watts"][1:], h["pwr_prop_watts"][1:], t, t[1:]) if p <= 0)
    return {
        "miles": st["dist_meters"] / M_PER_MILE,
        "met": bool(st["cyc_met_overall"]),
        "road": (st["energy_drag_joules"] + st["energy_rr_joules"]) * wh,
        "crank": (fc["state"]["energy_prop_joules"] + fc["state"]["energy_aux_joules"]) * wh,
        "fuel": fc["state"]["energy_fuel_joules"] * wh,
        "fuel_idle_or_braking": idle * wh,
    }


def evsim_run(vehicle: Path, cycle: str, out: Path) -> dict:
    """evsim's fuel (summary.json), engine work and road load over a cycle, in Wh; the engine's
    work and its fuel at idle or braking from timeseries.csv."""
    cf.evsim("run", "--vehicle", str(vehicle), "--cycle", cycle, "--out", str(out),
             "--no-plots", "-q")
    s = json.loads((out / "summary.json").read_text())
    crank = idle = 0.0
    with open(out / "timeseries.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    for prev, row in zip(rows, rows[1:]):
        h = float(row["time_s"]) - float(prev["time_s"])
        power = float(row["engine_torque_nm"]) * float(row["engine_speed_rpm"]) * math.pi / 30
        crank += max(power, 0.0) * h
        if float(row["shaft_power_w"]) <= 0:
            idle += float(row["fuel_power_w"]) * h
    fuel = s["fuel"]
    wh_per_gallon = fuel["fuel_energy_wh"] / fuel["fuel_l"] * L_PER_US_GALLON
    expected = EVSIM_GASOLINE_J_PER_L * L_PER_US_GALLON / 3600
    if abs(wh_per_gallon / expected - 1) > 1e-9:
        sys.exit(f"error: evsim's gallon of gasoline holds {wh_per_gallon:.1f} Wh, this script "
                 f"assumes {expected:.1f}: update EVSIM_GASOLINE_J_PER_L")
    return {
        "miles": s["distance_km"] * 1000 / M_PER_MILE,
        "met": s["trace_miss_max_kmh"] <= 0.1,
        "road": s["ledger"]["aero_wh"] + s["ledger"]["rolling_wh"],
        "crank": crank / 3600,
        "fuel": fuel["fuel_energy_wh"],
        "fuel_idle_or_braking": idle / 3600,
        "mpg": fuel["fuel_economy_mpg"],
        "basis": fuel["fuel_economy_basis"],
    }


def mpg(run: dict, wh_per_gallon: float) -> float:
    """Miles per gallon of a run whose fuel is counted at wh_per_gallon."""
    return run["miles"] / (run["fuel"] / wh_per_gallon)


def print_car(resource: str, info: dict, fs_runs: dict, ev_runs: dict, ftp: dict,
              wh_per_gallon: float) -> None:
    """One car's table: mpg on each cycle, the FTP-75 in evsim, where the energy goes, and what
    FASTSim models that evsim does not."""
    print(f"  {info['name']}  ({resource}: {info['power_kw']:.1f} kW; assumed "
          f"{info['displacement_l']:.2f} L, {info['gears']} gears, N/V {info['n_per_v']:g} "
          "rpm/mph)")
    print("    cycle     FASTSim     evsim   evsim vs FASTSim")
    for c in CYCLES:
        f, e = mpg(fs_runs[c], wh_per_gallon), ev_runs[c]["mpg"]
        flag = "" if fs_runs[c]["met"] and ev_runs[c]["met"] else "   (a tool missed the trace)"
        print(f"    {c.upper():6} {f:8.2f} mpg {e:6.2f} mpg   {cf.pct(e, f):+6.1f} %{flag}")
    same_as_udds = abs(cf.pct(ftp["mpg"], ev_runs["udds"]["mpg"])) < 0.01
    if ftp["basis"] == "ftp_composite" and same_as_udds:
        note = "evsim's FTP composite: its UDDS figure, no warm-up"
    else:
        note = f"evsim's {ftp['basis']} figure"
    print(f"    FTP-75        -    {ftp['mpg']:6.2f} mpg   ({note}; FASTSim ships no FTP-75)")
    print("    Wh over the cycle, FASTSim | evsim        "
          + "".join(f"{c.upper():>22}" for c in CYCLES))
    rows = [("drag + rolling", "road"), ("engine work at the crank", "crank"),
            ("fuel", "fuel"), ("fuel at idle or braking", "fuel_idle_or_braking")]
    for label, key in rows:
        cells = "".join(f"{fs_runs[c][key]:11.1f} | {ev_runs[c][key]:8.1f}" for c in CYCLES)
        print(f"      {label:36}{cells}")
    cells = "".join(f"{fs_runs[c]['crank'] / fs_runs[c]['fuel'] * 100:9.1f} % | "
                    f"{ev_runs[c]['crank'] / ev_runs[c]['fuel'] * 100:6.1f} %" for c in CYCLES)
    print(f"      {'engine mean efficiency':36}{cells}")
    if info["lacks"]:
        print(f"    FASTSim models, evsim does not: {', '.join(info['lacks'])}")


def stage1() -> None:
    py = cf.ensure_venv()
    cmd = [str(py), str(Path(__file__).resolve()), "--in-venv"]
    sys.exit(subprocess.run(cmd, env=cf.clean_env()).returncode)


def stage2() -> None:
    if any(v in os.environ for v in cf.BACKTRACE_VARS):
        os.execve(sys.executable, [sys.executable, *sys.argv], cf.clean_env())
    import warnings

    import fastsim as fs

    warnings.simplefilter("ignore", DeprecationWarning)
    if fs.__version__ != cf.FASTSIM_VERSION:
        sys.exit(f"error: this is fastsim {fs.__version__}, expected {cf.FASTSIM_VERSION}")
    cf.ensure_evsim()
    resources = conventional_resources(fs)
    cycles = {c: fs.Cycle.from_resource(f"{c}.csv") for c in CYCLES}
    wh_per_gallon = EVSIM_GASOLINE_J_PER_L * L_PER_US_GALLON / 3600

    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"FASTSim {fs.__version__} vs evsim: FASTSim's conventional cars on UDDS and HWFET")
    print(f"  FASTSim vehicles  {', '.join(resources)} (pt_type Conv)")
    print("  evsim vehicles    converted from them into a temporary folder (assumptions: "
          "this script's docstring)")
    print(f"  machine           {platform.system()} {platform.machine()}, {os.cpu_count()} CPUs, "
          f"Python {platform.python_version()}, load average {load:.2f} at start")
    print(f"  RUST_BACKTRACE    {os.environ.get('RUST_BACKTRACE', 'unset')}")
    print()
    own = cf.pct(FASTSIM_KWH_PER_GALLON * 1000, wh_per_gallon)
    print(f"Fuel economy, unadjusted, both at one gallon: evsim's Tier 2 gasoline, "
          f"{wh_per_gallon / 1000:.2f} kWh (FASTSim's own mpgge counts "
          f"{FASTSIM_KWH_PER_GALLON} kWh: {own:+.1f} %)")
    print("  Validation figures: none (FASTSim 3.1.0's vehicle files and resources carry no "
          "measured or label figures)")

    with tempfile.TemporaryDirectory(prefix="evsim-fastsim-conv-") as tmp_name:
        tmp = Path(tmp_name)
        files, names = {}, {}
        for i, resource in enumerate(resources):
            toml, info = convert(fs, resource)
            files[resource], names[resource] = tmp / f"car{i}.toml", info["name"]
            files[resource].write_text(toml)
            veh = fs.Vehicle.from_resource(resource)
            fs_runs = {c: fastsim_run(fs, veh, cyc) for c, cyc in cycles.items()}
            ev_runs = {c: evsim_run(files[resource], c, tmp / f"car{i}-{c}") for c in CYCLES}
            ftp = evsim_run(files[resource], "ftp75", tmp / f"car{i}-ftp75")
            print()
            print_car(resource, info, fs_runs, ev_runs, ftp, wh_per_gallon)
        print(flush=True)

        timed = resources[0]
        veh = fs.Vehicle.from_resource(timed)
        fs_times = cf.time_fastsim(fs, veh, cycles[TIMED_CYCLE])
        bench = cf.evsim_bench(TIMED_CYCLE, vehicle=files[timed])
        bench_hist = cf.evsim_bench(TIMED_CYCLE, "--history", vehicle=files[timed])
        veh.set_save_interval(None)
        fs_times_nohist = cf.time_fastsim(fs, veh, cycles[TIMED_CYCLE])

    f10, fmed, f90 = (t * 1e6 for t in cf.quantiles(fs_times))
    e10, emed, e90 = bench["p10_us"], bench["median_us"], bench["p90_us"]
    fnh = statistics.median(fs_times_nohist) * 1e6
    ehist = bench_hist["median_us"]
    print(f"Time per {TIMED_CYCLE.upper()} run of the {names[timed]} ({timed}, "
          f"{bench['steps']} steps of 1 s), median of {cf.RUNS} runs after {cf.WARMUP} untimed "
          "warm-up runs")
    print(f"  FASTSim  fastsim.SimDrive(veh, cyc).run()   {fmed:9.1f} µs"
          f"   (p10 {f10:.1f}, p90 {f90:.1f})")
    print(f"  evsim    evsim bench --runs {cf.RUNS}            {emed:9.1f} µs"
          f"   (p10 {e10:.1f}, p90 {e90:.1f})")
    print("  with the same recording on both sides (for information; not the headline):")
    print(f"    no per-step history: FASTSim set_save_interval(None) {fnh:.1f} µs, "
          f"evsim (default) {emed:.1f} µs: {fnh / emed:.1f}x")
    print(f"    per-step history:    FASTSim (default) {fmed:.1f} µs, evsim --history "
          f"{ehist:.1f} µs: {fmed / ehist:.1f}x")
    print(f"speedup: {fmed / emed:.1f}x")


if __name__ == "__main__":
    if "--in-venv" in sys.argv[1:]:
        stage2()
    else:
        stage1()
