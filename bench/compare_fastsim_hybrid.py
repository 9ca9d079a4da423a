#!/usr/bin/env python3
"""evsim's power-split hybrid against FASTSim 3.1.0's hybrid on the same generation of Prius:
fuel economy on UDDS and HWFET beside the EPA 2022 test car list's, and the time of one UDDS
run, side by side.

Run from anywhere:  python3 bench/compare_fastsim_hybrid.py

Stage 1 (standard library only): compare_fastsim.py's bench/.venv (fastsim==3.1.0), then this
file again inside it. Stage 2 (`--in-venv`): FASTSim's `2016_TOYOTA_Prius_Two.yaml` and evsim's
`vehicles/toyota-prius-2022.toml` (both the fourth generation, 2016 to 2022) each run as its
own tool's file on UDDS and HWFET; the UDDS run timed RUNS times after a warm-up in each, and
last `speedup: N.Nx` is printed.

Not the same parameters: FASTSim's file is its own (an engine efficiency over the fraction of
its peak power, one transmission efficiency, its hybrid controller with its speed and
acceleration buffers); evsim's is built from the EPA list row and Toyota's specifications (its
header). FASTSim's figure is its own fuel over the cycle, with whatever net change its pack
made; evsim's is J1711-corrected to no net change (its run API runs a second cycle for it where
the first is outside the 1 % tolerance, and the timing includes that second run).
"""

from __future__ import annotations

import json
import statistics
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import compare_fastsim as cf  # noqa: E402  (the venv, the evsim binary)

REPO = Path(__file__).resolve().parent.parent
PRIUS = REPO / "vehicles" / "toyota-prius-2022.toml"
FASTSIM_PRIUS = "2016_TOYOTA_Prius_Two.yaml"
# The EPA 2022 test car list's Prius (test vehicle 16-ZV1H), unadjusted mpg.
EPA = {"udds": None, "hwfet": 71.2, "ftp75": 78.0}
FASTSIM_KWH_PER_GALLON = 33.7  # FASTSim's gallon of gasoline equivalent (its mpgge)
RUNS, WARMUP = 100, 10


def fastsim_mpg(fs, veh, cycle: str) -> tuple[float, float]:
    cyc = fs.Cycle.from_resource(f"{cycle}.csv")
    sd = fs.SimDrive(veh, cyc)
    (sd.run if hasattr(sd, "run") else sd.walk)()
    d = sd.to_dict()
    vs = d["veh"]["state"]
    hev = cf.only_value(d["veh"]["pt_type"], "pt_type")
    fuel_kwh = hev["fc"]["state"]["energy_fuel_joules"] / 3.6e6
    miles = vs["dist_meters"] / 1609.344
    return miles / (fuel_kwh / FASTSIM_KWH_PER_GALLON), vs["dist_meters"]


def time_fastsim(fs, veh) -> list[float]:
    cyc = fs.Cycle.from_resource("udds.csv")
    for _ in range(WARMUP):
        sd = fs.SimDrive(veh, cyc)
        (sd.run if hasattr(sd, "run") else sd.walk)()
    times = []
    for _ in range(RUNS):
        sd = fs.SimDrive(veh, cyc)
        solve = sd.run if hasattr(sd, "run") else sd.walk
        t0 = time.perf_counter_ns()
        solve()
        times.append((time.perf_counter_ns() - t0) * 1e-9)
    return times


def evsim_mpg(cycle: str, tmp: Path) -> float:
    out = tmp / cycle
    cf.evsim("run", "--vehicle", str(PRIUS), "--cycle", cycle, "--out", str(out), "-q",
             "--force")
    s = json.loads((out / "summary.json").read_text())
    return s["hybrid"]["correction"]["fuel_economy_mpg"]


def stage2() -> None:
    import tempfile

    import fastsim as fs

    cf.ensure_evsim()
    veh = fs.Vehicle.from_resource(FASTSIM_PRIUS)
    print(f"FASTSim {fs.__version__}'s {FASTSIM_PRIUS} against evsim's {PRIUS.name}")
    print(f"{'cycle':8} {'EPA list':>9} {'FASTSim':>9} {'evsim':>9}   (unadjusted mpg)")
    with tempfile.TemporaryDirectory() as tmp:
        for cycle in ("udds", "hwfet"):
            f_mpg, _ = fastsim_mpg(fs, veh, cycle)
            e_mpg = evsim_mpg(cycle, Path(tmp))
            epa = EPA[cycle]
            epa_s = f"{epa:9.1f}" if epa else f"{'-':>9}"
            print(f"{cycle:8} {epa_s} {f_mpg:9.1f} {e_mpg:9.1f}")
    # Both without a per-step history (FASTSim's save interval off; evsim's summary only).
    quiet = fs.Vehicle.from_resource(FASTSIM_PRIUS)
    quiet.set_save_interval(None)
    rounds = []
    for _ in range(3):
        f = statistics.median(time_fastsim(fs, quiet)) * 1e6
        bench = json.loads(cf.evsim("bench", "--vehicle", str(PRIUS), "--cycle", "udds",
                                    "--runs", str(RUNS)).stdout)
        rounds.append((f, bench["median_us"]))
    fmed = statistics.median(r[0] for r in rounds)
    emed = statistics.median(r[1] for r in rounds)
    print(f"UDDS run, median of {RUNS} runs in each of 3 alternated rounds:")
    print(f"  FASTSim  SimDrive(veh, cyc).run(), no history  {fmed:9.1f} µs")
    print(f"  evsim    run() with J1711's second run         {emed:9.1f} µs")
    print(f"speedup: {fmed / emed:.1f}x")


if __name__ == "__main__":
    if "--in-venv" in sys.argv:
        stage2()
    else:
        py = cf.ensure_venv()
        r = subprocess.run([str(py), __file__, "--in-venv"], env=cf.clean_env())
        sys.exit(r.returncode)
