"""A tour of evsim from Python, as in a notebook: load a vehicle, run it, plot it, sweep it.

    pip install crates/evsim-py          # once, from the repository root (needs Rust)
    python examples/python_tour.py       # from the repository root

Plots need matplotlib and the sweep's table pandas; without them those steps are skipped.
"""

import os
import pathlib

import evsim

ROOT = pathlib.Path(__file__).resolve().parents[1]

# 1. A vehicle file, read and checked; keys can be read and overridden (the checks of --set).
tesla = evsim.Vehicle.from_file(ROOT / "vehicles" / "tesla-model-3-lr-awd-2022.toml")
print(tesla, "test mass", tesla.get("body.mass_kg"), "kg")

# 2. A run over a built-in cycle: the summary is summary.json's, the history numpy arrays.
run = evsim.run(tesla, "udds")
s = run.summary
print(f"UDDS: {s['consumption_wh_per_mi_wall']:.1f} Wh/mi at the wall, "
      f"{s['regen_energy_wh']:.0f} Wh regenerated, ledger closes to "
      f"{run.ledger['closure_relative_error']:.1e}")
h = run.history
print(f"{len(h['time_s'])} samples of {len(h)} signals: {', '.join(list(h)[:6])}, ...")

# 3. Speed and battery power, if matplotlib is installed.
try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(9, 5))
    top.plot(h["time_s"], h["target_speed_kmh"], label="trace")
    top.plot(h["time_s"], h["speed_kmh"], label="achieved", linestyle="--")
    top.set_ylabel("speed (km/h)")
    top.legend()
    bottom.plot(h["time_s"], h["battery_power_w"] / 1e3)
    bottom.set_ylabel("battery power (kW)")
    bottom.set_xlabel("time (s)")
    fig.suptitle(f"{tesla.name} on UDDS")
    os.makedirs("out", exist_ok=True)
    fig.savefig("out/python_tour.png", dpi=100)
    print("wrote out/python_tour.png")
except ImportError:
    print("(matplotlib is not installed: no plot)")

# 4. A small sweep, in parallel with the GIL released, into a DataFrame.
table = evsim.sweep({
    "vehicle": str(ROOT / "vehicles" / "tesla-model-3-lr-awd-2022.toml"),
    "cycles": ["udds", "hwfet"],
    "parameter": [
        {"key": "body.mass_kg", "start": 1700.0, "stop": 2300.0, "step": 100.0},
        {"key": "aux.power_w", "values": [300.0, 1500.0]},
    ],
})
try:
    df = table.to_pandas()
    pivot = df.pivot_table(index="body.mass_kg", columns=["cycle", "aux.power_w"],
                           values="consumption_wh_per_mi_wall")
    print(pivot.round(1))
except ImportError:
    print("(pandas is not installed)", len(table), "rows:", list(table.keys())[:5])

# 5. Many vehicles at once, and the paper's model.
fleet = [tesla.with_overrides({"driveline.gear_ratio": g}) for g in (8.0, 9.0, 10.0)]
many = evsim.run_many(fleet, "us06")
print("US06 Wh/km by gear ratio:", many["consumption_wh_per_km"].round(1).tolist())
paper = evsim.run_paper(save_interval=0)
print(f"paper: motoring {paper.summary['motoring_energy_wh']:.1f} Wh (paper 745), "
      f"regeneration {paper.summary['regen_energy_wh']:.1f} Wh (paper -413)")
