#!/usr/bin/env python3
"""Fits the engine's warm-up and each technology's constants on the training half of the EPA list.

    python3 bench/fit_engines.py TEST_CAR_LIST.csv [--evsim target/release/evsim]

The list is imported once (`evsim import epa-test-car-list`); every fit takes only the usable
engine vehicles whose manufacturer sorts from A to M, and varies constants for all of them at
once through `evsim validate --set`, by Nelder-Mead within the bounds.

1. The warm-up, over all technologies: the thermal node's heat capacity per litre and the power
   of the oil's viscosity the friction scales by, minimising the mean absolute difference of the
   FTP's bag 1 over bag 3 (the cold start's cost, which the list measures for every car) plus
   the 20 °F FTP's mean absolute error. The exponent is held to the 0.15 to 0.35 of the
   literature (Shayler et al.), the capacity to 10 to 80 kJ/(K·L).
2. For each technology, with the warm-up found: a scale on the friction mean effective
   pressure's three terms, a scale on the closed-throttle pumping pressure and the gross
   indicated efficiency, minimising the mean of the FTP composite's and the HWFET's mean absolute
   errors (unadjusted mpg). It prints the fitted values and the
figures of the training half, the held-out half (N to Z, which takes no part in the fit) and all
of that technology. The values go into `TECHNOLOGIES` (crates/evsim/src/powertrain/conventional/
file.rs) by hand, frozen there.

START holds the constants the fit starts from: the sources' values (Heywood's friction correlation,
the text's pumping and efficiency ranges), which `TECHNOLOGIES` held before the fit; it now holds
the fitted ones (docs/engine-model.md gives both). The fit sets every constant it varies
through `--set`, so it ends where it did whatever the build holds.
"""
import argparse
import csv
import io
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fit_fleet import nelder_mead  # noqa: E402

# technology: (friction kPa [f0, f1, f2], pumping kPa, indicated efficiency)
START = {
    "direct_injection": ([75.0, 15.0, 5.0], 70.0, 0.385),
    "turbo_direct_injection": ([85.0, 15.0, 5.0], 55.0, 0.375),
    "atkinson": ([75.0, 15.0, 5.0], 45.0, 0.405),
    "diesel": ([100.0, 20.0, 6.0], 10.0, 0.45),
}
# warm-up: heat capacity kJ/(K·L), viscosity exponent
WARMUP_START = [15.0, 0.24]
WARMUP_STEPS = [15.0, 0.05]
WARMUP_BOUNDS = [(10.0, 80.0), (0.15, 0.35)]
# friction scale, pumping scale, efficiency: start offsets and bounds (the efficiency within the
# ranges of Heywood's §9.2 and §10.7 for each kind of engine)
STEPS = [0.15, 0.2, 0.02]
BOUNDS = {
    "diesel": [(0.6, 1.3), (0.5, 1.5), (0.44, 0.52)],
}
SI_BOUNDS = [(0.6, 1.3), (0.5, 1.5), (0.35, 0.45)]


def technology_of(path):
    with open(path) as f:
        for line in f:
            if line.startswith("technology ="):
                return line.split('"')[1]
    return None


def subsets(fleet):
    """The index's rows by technology (usable engine vehicles only), and its header."""
    with open(os.path.join(fleet, "index.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    by = {}
    for r in rows:
        if r["powertrain"] != "conventional" or r["status"] != "ok" or not r["file"]:
            continue
        by.setdefault(technology_of(os.path.join(fleet, r["file"])), []).append(r)
    return by, list(rows[0].keys())


def write_index(folder, fleet, rows, header):
    os.makedirs(folder, exist_ok=True)
    for r in rows:
        link = os.path.join(folder, r["file"])
        if not os.path.exists(link):
            os.symlink(os.path.join(fleet, r["file"]), link)
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=header)
    w.writeheader()
    w.writerows(rows)
    with open(os.path.join(folder, "index.csv"), "w", newline="") as f:
        f.write(buf.getvalue())


def warmup_sets(w):
    return [f"engine.thermal_mass_kj_per_k_l={w[0]:.4f}", f"engine.friction_viscosity_exponent={w[1]:.4f}"]


def tech_sets(tech, x):
    friction = [x[0] * f for f in START[tech][0]]
    return [
        f"engine.friction_kpa=[{', '.join(f'{v:.4f}' for v in friction)}]",
        f"engine.pumping_kpa={x[1] * START[tech][1]:.4f}",
        f"engine.indicated_efficiency={x[2]:.5f}",
    ]


def validate(evsim, folder, sets):
    cmd = [evsim, "validate", folder, "-q", "--no-plots", "--out", folder]
    for s in sets:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True)
    with open(os.path.join(folder, "validation-engines.json")) as f:
        return json.load(f)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("list")
    p.add_argument("--evsim", default="target/release/evsim")
    a = p.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        fleet = os.path.join(tmp, "fleet")
        subprocess.run([a.evsim, "import", "epa-test-car-list", a.list, "--out", fleet, "-q"], check=True)
        by, header = subsets(fleet)
        train_all = [r for rows in by.values() for r in rows if r["manufacturer"][:1].upper() <= "M"]
        wfolder = os.path.join(tmp, "warmup-train")
        write_index(wfolder, fleet, train_all, header)

        def clamp_w(x):
            return [min(max(v, lo), hi) for v, (lo, hi) in zip(x, WARMUP_BOUNDS)]

        def fw(x):
            s = validate(a.evsim, wfolder, warmup_sets(clamp_w(x)))["all"]
            return s["bag1_over_bag3"]["mean_absolute_error"] + s["cold_ftp"]["mean_absolute_error"]

        w, score = nelder_mead(fw, WARMUP_START, WARMUP_STEPS, iterations=40)
        w = clamp_w(w)
        s = validate(a.evsim, wfolder, warmup_sets(w))["all"]
        print(f"warm-up: thermal_mass_kj_per_k_l {w[0]:.1f}, friction_viscosity_exponent {w[1]:.3f} "
              f"(training: bag 1/bag 3 {s['bag1_over_bag3']['mean_error']:+.3f} mean, "
              f"{s['bag1_over_bag3']['mean_absolute_error']:.3f} MAE; 20 °F FTP "
              f"{100 * s['cold_ftp']['mean_error']:+.1f} % mean, {100 * s['cold_ftp']['mean_absolute_error']:.1f} % MAE)")
        for tech, rows in sorted(by.items(), key=lambda kv: str(kv[0])):
            if tech not in START:
                continue
            train = [r for r in rows if r["manufacturer"][:1].upper() <= "M"]
            if len(train) < 5:
                print(f"{tech}: {len(train)} training vehicles, not fitted")
                continue
            tfolder = os.path.join(tmp, f"{tech}-train")
            write_index(tfolder, fleet, train, header)

            bounds = BOUNDS.get(tech, SI_BOUNDS)

            def clamp(x):
                return [min(max(v, lo), hi) for v, (lo, hi) in zip(x, bounds)]

            def f(x):
                s = validate(a.evsim, tfolder, warmup_sets(w) + tech_sets(tech, clamp(x)))["all"]
                return 0.5 * (s["ftp"]["mean_absolute_error"] + s["hwfet"]["mean_absolute_error"])

            x0 = [1.0, 1.0, START[tech][2]]
            x, score = nelder_mead(f, x0, STEPS, iterations=60)
            x = clamp(x)
            afolder = os.path.join(tmp, f"{tech}-all")
            write_index(afolder, fleet, rows, header)
            v = validate(a.evsim, afolder, warmup_sets(w) + tech_sets(tech, x))
            friction = [round(x[0] * f, 2) for f in START[tech][0]]
            print(f"{tech}: {len(train)} training of {len(rows)}; friction_kpa {friction}, "
                  f"pumping_kpa {x[1] * START[tech][1]:.1f}, indicated_efficiency {x[2]:.4f} "
                  f"(objective {100 * score:.2f} %)")
            for half in ["training", "held_out", "all"]:
                s = v[half]
                print(f"  {half:<9} FTP {100 * s['ftp']['mean_absolute_error']:.2f} % "
                      f"(mean {100 * s['ftp']['mean_error']:+.2f}), HWFET "
                      f"{100 * s['hwfet']['mean_absolute_error']:.2f} % (mean {100 * s['hwfet']['mean_error']:+.2f}), "
                      f"{s['ftp']['vehicles']} vehicles")


if __name__ == "__main__":
    main()
