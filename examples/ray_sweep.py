"""An evsim sweep split into shards that run as Ray tasks, joined into one table.

Each shard is one `ray.remote` task that runs `evsim.sweep(..., shard=(i, n))`, filling the
cores Ray gives it with evsim's own threads (the GIL is released while it runs); the driver
joins the shards' columns in case order. The rows are those of `evsim sweep` on one machine,
to the bit, whatever the number of shards or threads.

    python examples/ray_sweep.py                                  # a local Ray, 4 shards
    python examples/ray_sweep.py examples/sweep-10k.toml --shards 16 --address ray://head:10001

On a cluster the workers must see the sweep's files (the sweep file, its vehicle, any cycle
CSVs): pass `--ship` to send this folder's parent with the job (Ray's `runtime_env` working
directory), or keep the files on a shared file system at the same path. See docs/python.md.
"""

from __future__ import annotations

import argparse
import os
import pathlib
import time

import numpy as np

import evsim

HERE = pathlib.Path(__file__).resolve().parent


def run_shard(spec: str, i: int, n: int, threads: int | None) -> dict[str, np.ndarray]:
    """Shard i (1-based) of n, as columns (plain numpy arrays, which Ray moves cheaply)."""
    return evsim.sweep(spec, threads=threads, shard=(i, n)).columns


def ray_sweep(
    spec: str | os.PathLike[str],
    shards: int = 4,
    address: str | None = None,
    cpus_per_shard: int = 1,
    ship: bool = False,
) -> dict[str, np.ndarray]:
    """Runs the sweep file `spec` as `shards` Ray tasks and returns its columns, in case order.

    `address` is a Ray cluster's address (None: start or join a local Ray); each task asks
    Ray for `cpus_per_shard` CPUs and runs that many evsim threads.
    """
    import ray

    spec = str(pathlib.Path(spec).resolve())
    if not ray.is_initialized():
        runtime_env = {"working_dir": str(HERE.parent), "excludes": ["target/"]} if ship else None
        ray.init(address=address, runtime_env=runtime_env, include_dashboard=False,
                 log_to_driver=False)
    task = ray.remote(num_cpus=cpus_per_shard)(run_shard)
    # With a shipped working directory, the workers see the files at the same relative path.
    if ship:
        spec = os.path.relpath(spec, HERE.parent)
    futures = [task.remote(spec, i, shards, cpus_per_shard) for i in range(1, shards + 1)]
    parts = ray.get(futures)
    columns = {}
    for name in parts[0]:
        columns[name] = np.concatenate([np.asarray(p[name]) for p in parts])
    case = columns["case"]
    assert (np.diff(case) == 1).all(), "the shards do not join into consecutive cases"
    return columns


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("sweep", nargs="?", default=str(HERE / "sweep-10k.toml"))
    ap.add_argument("--shards", type=int, default=4)
    ap.add_argument("--address", default=None, help="a Ray cluster's address (default: local)")
    ap.add_argument("--cpus-per-shard", type=int, default=1)
    ap.add_argument("--ship", action="store_true", help="send the repository with the job")
    args = ap.parse_args()
    start = time.perf_counter()
    columns = ray_sweep(args.sweep, args.shards, args.address, args.cpus_per_shard, args.ship)
    elapsed = time.perf_counter() - start
    n = len(columns["case"])
    failed = sum(e is not None for e in columns["error"])
    c = columns["consumption_wh_per_km"]
    print(f"{n} cases in {args.shards} shards, {elapsed:.2f} s ({failed} could not run)")
    print(f"consumption {np.nanmin(c):.1f} to {np.nanmax(c):.1f} Wh/km")


if __name__ == "__main__":
    main()
