#!/usr/bin/env python3
"""Fits the global defaults of imported vehicles on the training half of an imported fleet.

    python3 bench/fit_fleet.py TEST_CAR_LIST.csv [--evsim target/release/evsim]

The fit imports the list with the defaults in KEYS changed (`evsim import epa-test-car-list
--default`), validates the fleet, and minimises the mean of the
UDDS and HWFET mean absolute errors over the usable vehicles whose manufacturer sorts from A to
M, by Nelder-Mead within the bounds. It prints the fitted values and the figures of the
training half, the held-out half (N to Z) and all; the held-out half takes no part in the fit.
The values found go into `evsim::epa::DEFAULTS` by hand, frozen there.
"""
import argparse
import json
import os
import subprocess
import tempfile

KEYS = [
    # default, start, low, high
    ("motor_loss_scale", 1.0, 0.5, 2.0),  # beyond, the PM map leaves the 95-97 % peaks of published maps
    ("standby_w_per_unit", 100.0, 0.0, 1500.0),
    ("charger_efficiency", 0.92, 0.80, 0.99),
    # a silicon inverter's loss at its peak current, 400 V: 0 to 3 % of peak power
    ("inverter_linear", 0.015, 0.0, 0.03),
]


def figures(evsim, source, values, out):
    fleet = os.path.join(out, "fleet")
    cmd = [evsim, "import", "epa-test-car-list", source, "--out", fleet, "-q"]
    for (k, _, _, _), v in zip(KEYS, values):
        cmd += ["--default", f"{k}={v:.6g}"]
    subprocess.run(cmd, check=True)
    cmd = [evsim, "validate", fleet, "-q", "--no-plots", "--out", out]
    subprocess.run(cmd, check=True)
    with open(os.path.join(out, "validation.json")) as f:
        return json.load(f)


def objective(v):
    t = v["training"]
    return 0.5 * (t["udds"]["mean_absolute_error"] + t["hwfet"]["mean_absolute_error"])


def nelder_mead(f, x0, steps, iterations=120):
    n = len(x0)
    simplex = [list(x0)]
    for i in range(n):
        x = list(x0)
        x[i] += steps[i]
        simplex.append(x)
    scores = [f(x) for x in simplex]
    for _ in range(iterations):
        order = sorted(range(n + 1), key=lambda i: scores[i])
        simplex = [simplex[i] for i in order]
        scores = [scores[i] for i in order]
        centroid = [sum(x[j] for x in simplex[:-1]) / n for j in range(n)]
        worst = simplex[-1]
        reflect = [c + (c - w) for c, w in zip(centroid, worst)]
        fr = f(reflect)
        if fr < scores[0]:
            expand = [c + 2 * (c - w) for c, w in zip(centroid, worst)]
            fe = f(expand)
            simplex[-1], scores[-1] = (expand, fe) if fe < fr else (reflect, fr)
        elif fr < scores[-2]:
            simplex[-1], scores[-1] = reflect, fr
        else:
            contract = [c + 0.5 * (w - c) for c, w in zip(centroid, worst)]
            fc = f(contract)
            if fc < scores[-1]:
                simplex[-1], scores[-1] = contract, fc
            else:
                best = simplex[0]
                simplex = [best] + [[b + 0.5 * (x - b) for b, x in zip(best, s)] for s in simplex[1:]]
                scores = [scores[0]] + [f(x) for x in simplex[1:]]
        if max(scores) - min(scores) < 1e-6:
            break
    i = min(range(n + 1), key=lambda i: scores[i])
    return simplex[i], scores[i]


def main():
    p = argparse.ArgumentParser()
    p.add_argument("source")
    p.add_argument("--evsim", default="target/release/evsim")
    a = p.parse_args()
    out = tempfile.mkdtemp()

    def clamp(x):
        return [min(max(v, lo), hi) for v, (_, _, lo, hi) in zip(x, KEYS)]

    def f(x):
        return objective(figures(a.evsim, a.source, clamp(x), out))

    x0 = [k[1] for k in KEYS]
    steps = [0.2 * (k[3] - k[2]) for k in KEYS]
    x, score = nelder_mead(f, x0, steps)
    x = clamp(x)
    v = figures(a.evsim, a.source, x, out)
    print("fitted on the training half (manufacturers A to M):")
    for (k, _, _, _), value in zip(KEYS, x):
        print(f"  {k} = {value:.4g}")
    for name in ["training", "held_out", "all"]:
        s = v[name]
        print(
            f"  {name:9s} UDDS: n {s['udds']['vehicles']}, mean {100*s['udds']['mean_error']:+.1f} %, "
            f"MAE {100*s['udds']['mean_absolute_error']:.1f} %, within 5 % {100*s['udds']['within_5_percent']:.0f} %; "
            f"HWFET: mean {100*s['hwfet']['mean_error']:+.1f} %, MAE {100*s['hwfet']['mean_absolute_error']:.1f} %, "
            f"within 5 % {100*s['hwfet']['within_5_percent']:.0f} %"
        )


if __name__ == "__main__":
    main()
