"""Runs a tree's episodes as shards on a Ray cluster and merges them into the whole run's report.

    python -m arbor.ray_eval TREE --episodes N --seed S --shards M --json OUT [--address ADDR]

Each shard is a Ray task running ``arbor.run(..., shard=(k, M))``: a contiguous block of the
episodes, each with the seed it has in the whole run, so the merged report is the one
``run-tree TREE --episodes N --seed S`` gives (the wall time is the longest shard's). Without
``--address`` Ray starts a local cluster; ``--address auto`` or ``ray://host:10001`` joins an
existing one. Every node must see the tree and its scene files at the same path (a shared
checkout), and have the ``arbor`` package installed.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time


def _shard(path, name, episodes, seed, world, shard, threads):
    import arbor

    return arbor.run(
        path, episodes=episodes, seed=seed, world=world, shard=shard, threads=threads, name=name
    )


def write_atomic(path: str, text: str) -> None:
    """Writes the whole file or nothing: a temporary file beside it, then a rename."""
    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(dir=folder, prefix=".ray_eval-", suffix=".json")
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m arbor.ray_eval", description=__doc__.split("\n\n")[0])
    p.add_argument("tree")
    p.add_argument("--episodes", type=int, required=True)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--shards", type=int, required=True)
    p.add_argument("--json", required=True, help="write the merged report here ('-' for stdout)")
    p.add_argument("--address", default=None, help="a Ray cluster to join (default: start a local one)")
    p.add_argument("--world", action="append", default=[], metavar="KEY=VALUE")
    p.add_argument("--threads-per-shard", type=int, default=1, help="CPUs each shard asks Ray for")
    a = p.parse_args(argv)
    if a.shards < 1 or a.episodes < 1:
        p.error("--shards and --episodes must be at least 1")

    import arbor
    import ray

    path = os.path.abspath(a.tree)
    arbor.validate(path)  # a bad tree fails here, located, before any task starts
    ray.init(address=a.address, log_to_driver=False, include_dashboard=False)
    task = ray.remote(num_cpus=a.threads_per_shard)(_shard)
    t0 = time.perf_counter()
    refs = [
        task.remote(path, a.tree, a.episodes, a.seed, a.world, (k, a.shards), a.threads_per_shard)
        for k in range(a.shards)
    ]
    reports = ray.get(refs)
    merged = arbor.merge(reports)
    wall = time.perf_counter() - t0
    text = json.dumps(merged, indent=2) + "\n"
    if a.json == "-":
        sys.stdout.write(text)
    else:
        write_atomic(a.json, text)
    print(
        f"{a.tree}: {merged['successes']}/{merged['episodes']} episodes succeeded "
        f"({100 * merged['success_rate']:.1f} %), seed {a.seed}; {a.shards} shards on Ray in {wall:.1f} s",
        file=sys.stderr,
    )
    ray.shutdown()
    return 0 if merged["successes"] == merged["episodes"] else 1


if __name__ == "__main__":
    sys.exit(main())
