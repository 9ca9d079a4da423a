"""examples/ray_sweep.py on a local Ray (skipped where ray is not installed): its shards join
into the rows of the whole sweep run at once."""

import importlib.util

import numpy as np
import pytest

import evsim
from conftest import ROOT

ray = pytest.importorskip("ray")


def load_example():
    spec = importlib.util.spec_from_file_location("ray_sweep", ROOT / "examples" / "ray_sweep.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_ray_shards_join_into_the_whole_sweep():
    example = load_example()
    sweep = ROOT / "examples" / "sweep-10k.toml"
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        columns = example.ray_sweep(sweep, shards=5)
    finally:
        ray.shutdown()
    whole = evsim.sweep(sweep)
    assert list(columns) == list(whole.keys())
    for name in whole.keys():
        if name in ("cycle", "error"):
            assert list(columns[name]) == list(whole[name])
        else:
            np.testing.assert_array_equal(columns[name], whole[name], err_msg=name)
