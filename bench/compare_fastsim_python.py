#!/usr/bin/env python3
"""FASTSim's Python API against evsim's, on the same Bolt and UDDS: per-run time including the
history as a pandas DataFrame, and a batch of 1,000 runs.

Run from anywhere:  python3 bench/compare_fastsim_python.py [--reinstall]

Stage 1 (any Python 3.10+, standard library only): the virtual environment bench/.venv of
compare_fastsim.py, with fastsim 3.1.0 from a wheel, and evsim's binding built from
crates/evsim-py into it (`--reinstall` builds it again). Stage 2 (in the venv) measures, and
ends with `python speedup: N.Nx` (FASTSim's run and DataFrame over evsim's).

The evsim vehicle is vehicles/chevrolet-bolt-ev-2020.toml (FASTSim's 2020 Bolt written as an
evsim file; see bench/README.md); FASTSim's is its shipped 2020 Bolt. Medians of many runs,
each tool timed in one process, one after the other, so that their ratio is taken within one
run of the script (the machine is shared and noisy).
"""

from __future__ import annotations

import json
import os
import platform
import statistics
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import compare_fastsim as cf  # noqa: E402  (the venv, the evsim binary, FASTSim's Bolt)

RUNS = 200
BATCH = 1000


def evsim_installed(py: Path) -> bool:
    r = subprocess.run([str(py), "-c", "import evsim"], capture_output=True, env=cf.clean_env())
    return r.returncode == 0


def stage1(reinstall: bool) -> None:
    py = cf.ensure_venv()
    if reinstall or not evsim_installed(py):
        print("building evsim's Python binding into bench/.venv (pip install crates/evsim-py) ...",
              flush=True)
        cmd = [str(py), "-m", "pip", "install", "--quiet", "--disable-pip-version-check",
               "--force-reinstall", "--no-deps", str(cf.REPO / "crates" / "evsim-py")]
        if subprocess.run(cmd, env=cf.clean_env()).returncode != 0:
            sys.exit("error: building the binding failed (it needs Rust and maturin from PyPI)")
    cmd = [str(py), str(Path(__file__).resolve()), "--in-venv"]
    sys.exit(subprocess.run(cmd, env=cf.clean_env()).returncode)


def median_us(f, runs: int = RUNS) -> float:
    for _ in range(runs // 10):
        f()
    times = []
    for _ in range(runs):
        t = time.perf_counter_ns()
        f()
        times.append(time.perf_counter_ns() - t)
    return statistics.median(times) / 1e3


def seconds(f) -> float:
    t = time.perf_counter()
    f()
    return time.perf_counter() - t


def stage2() -> None:
    import warnings

    import fastsim as fs

    import evsim

    warnings.simplefilter("ignore", DeprecationWarning)
    cf.ensure_evsim()
    bolt = cf.find_bolt(fs)
    fveh = fs.Vehicle.from_resource(bolt)
    fcyc = fs.Cycle.from_resource("udds.csv")
    ev = evsim.Vehicle.from_file(cf.VEHICLE_FILE)
    ecyc = evsim.Cycle.builtin("udds")

    def fastsim_frame():
        cf.run_once(fs, fveh, fcyc).to_dataframe()

    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"FASTSim {fs.__version__} and evsim {evsim.__version__} from Python: 2020 Chevrolet "
          "Bolt EV on UDDS")
    print(f"  machine   {platform.system()} {platform.machine()}, {os.cpu_count()} CPUs, "
          f"Python {platform.python_version()}, load average {load:.2f} at start")
    f_run = median_us(lambda: cf.run_once(fs, fveh, fcyc), RUNS // 4)
    f_frame = median_us(fastsim_frame, RUNS // 4)
    e_run = median_us(lambda: evsim.run(ev, ecyc, save_interval=0))
    e_hist = median_us(lambda: evsim.run(ev, ecyc).history)
    e_frame = median_us(lambda: evsim.run(ev, ecyc).to_pandas())
    rust = cf.evsim_bench("udds")["median_us"]
    rust_hist = cf.evsim_bench("udds", "--history")["median_us"]
    f_batch = seconds(lambda: [cf.run_once(fs, fveh, fcyc) for _ in range(BATCH)])
    e_batch1 = seconds(lambda: evsim.run_many([ev] * BATCH, ecyc, threads=1))
    e_batch = seconds(lambda: evsim.run_many([ev] * BATCH, ecyc))
    e_loop = seconds(lambda: [evsim.run(ev, ecyc, save_interval=0) for _ in range(BATCH)])

    print()
    print(f"Per UDDS run (median of {RUNS} evsim runs, {RUNS // 4} FASTSim runs)")
    print(f"  FASTSim  SimDrive(veh, cyc).run()                  {f_run:10.1f} µs")
    print(f"  FASTSim  ... and .to_dataframe()                   {f_frame:10.1f} µs")
    print(f"  evsim    evsim.run(v, c, save_interval=0)          {e_run:10.1f} µs"
          f"   (Rust alone, evsim bench: {rust:.1f} µs)")
    print(f"  evsim    evsim.run(v, c).history                   {e_hist:10.1f} µs"
          f"   (Rust alone, evsim bench --history: {rust_hist:.1f} µs)")
    print(f"  evsim    evsim.run(v, c).to_pandas()               {e_frame:10.1f} µs")
    print(f"  binding's cost over Rust: summary only {e_run - rust:+.1f} µs "
          f"({e_run / rust:.2f}x), with history {e_hist - rust_hist:+.1f} µs "
          f"({e_hist / rust_hist:.2f}x); target ≤ 1.2x + 20 µs")
    print()
    print(f"A batch of {BATCH} UDDS runs")
    print(f"  FASTSim  a Python loop (no batch call)             {f_batch:10.3f} s")
    print(f"  evsim    a Python loop of evsim.run                {e_loop:10.3f} s")
    print(f"  evsim    evsim.run_many(..., threads=1)            {e_batch1:10.3f} s")
    print(f"  evsim    evsim.run_many(...), {os.cpu_count()} threads"
          f"                 {e_batch:10.3f} s")
    print()
    print(json.dumps({
        "fastsim_run_us": f_run, "fastsim_run_frame_us": f_frame, "evsim_run_us": e_run,
        "evsim_run_history_us": e_hist, "evsim_run_frame_us": e_frame, "rust_run_us": rust,
        "rust_run_history_us": rust_hist, "fastsim_batch_s": f_batch,
        "evsim_loop_s": e_loop, "evsim_batch_1_thread_s": e_batch1, "evsim_batch_s": e_batch,
    }))
    print(f"batch speedup: {f_batch / e_batch:.1f}x")
    print(f"python speedup: {f_frame / e_frame:.1f}x")


if __name__ == "__main__":
    if "--in-venv" in sys.argv:
        stage2()
    else:
        stage1("--reinstall" in sys.argv)
