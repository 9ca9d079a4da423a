"""Vehicles, cycles, runs and tables pickle, so that they go to worker processes."""

import concurrent.futures
import multiprocessing
import pickle

import numpy as np

import evsim
from conftest import BOLT, TESLA


def test_vehicles_and_cycles_round_trip():
    v = evsim.Vehicle.from_file(TESLA).with_overrides({"body.mass_kg": 2000.0})
    back = pickle.loads(pickle.dumps(v))
    assert (back.name, back.origin, back.overrides) == (v.name, v.origin, v.overrides)
    assert back.to_toml() == v.to_toml()
    # A cycle of awkward values comes back to the bit (stored as raw doubles).
    t = np.cumsum(np.full(50, 0.1))
    c = evsim.Cycle.from_arrays(t, np.abs(np.sin(t)) * 7.3, grade_pct=np.cos(t) * 3.3, name="odd")
    cb = pickle.loads(pickle.dumps(c))
    assert cb.name == "odd"
    for name in ("time_s", "speed_mps", "grade_pct"):
        np.testing.assert_array_equal(getattr(cb, name), getattr(c, name))
    a = evsim.run(v, c, save_interval=0).summary
    b = evsim.run(back, cb, save_interval=0).summary
    assert a == b


def test_runs_and_tables_round_trip():
    run = evsim.run(evsim.Vehicle.from_file(BOLT), "udds")
    back = pickle.loads(pickle.dumps(run))
    assert back.summary == run.summary and back.ledger == run.ledger
    assert list(back.history) == list(run.history)
    for k in run.history:
        np.testing.assert_array_equal(back.history[k], run.history[k])
    paper = pickle.loads(pickle.dumps(evsim.run_paper(save_interval=100)))
    assert paper.history["quadrant"].dtype == np.uint8
    table = evsim.run_many([evsim.Vehicle.from_file(BOLT)], ["udds", "hwfet"])
    tb = pickle.loads(pickle.dumps(table))
    assert len(tb) == 2 and list(tb["cycle"]) == ["udds", "hwfet"]
    np.testing.assert_array_equal(tb["range_km"], table["range_km"])


def consumption(vehicle, cycle):
    return evsim.run(vehicle, cycle, save_interval=0).summary["consumption_wh_per_km"]


def test_a_worker_process_runs_what_it_was_sent():
    v = evsim.Vehicle.from_file(BOLT).with_overrides({"aux.power_w": 800.0})
    c = evsim.Cycle.builtin("hwfet")
    spawn = multiprocessing.get_context("spawn")
    with concurrent.futures.ProcessPoolExecutor(max_workers=1, mp_context=spawn) as pool:
        remote = pool.submit(consumption, v, c).result(timeout=120)
    assert remote == consumption(v, c)
