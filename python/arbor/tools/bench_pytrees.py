"""Baseline for `cargo bench --bench tick`: the same three trees in py_trees, timed per tick.

Not part of CI. Run: pip install py_trees && python3 -m arbor.tools.bench_pytrees
Prints one JSON line per tree: microseconds per tick and nanoseconds per node tick.
"""
import argparse
import importlib.metadata
import json
import time

import py_trees
from py_trees.behaviours import Failure, Running, Success
from py_trees.composites import Selector, Sequence


def tree_a():
    fallbacks = []
    for i in range(10):
        kids = [Failure(name=f"f{i}_{j}") for j in range(8)] + [Success(name=f"s{i}")]
        fallbacks.append(Selector(name=f"fb{i}", memory=False, children=kids))
    return Sequence(name="root", memory=False, children=fallbacks), 101


def tree_b():
    return Sequence(name="root", memory=True, children=[Success(name=f"s{i}") for i in range(7)]), 8


def tree_c():
    kids = [Success(name=f"c{i}") for i in range(99)] + [Running(name="run")]
    return Sequence(name="root", memory=False, children=kids), 101


def measure(make, seconds=2.0):
    root, nodes = make()
    tree = py_trees.trees.BehaviourTree(root)
    tree.setup()
    for _ in range(100):
        tree.tick()
    n, t0 = 0, time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        for _ in range(100):
            tree.tick()
        n += 100
    dt = (time.perf_counter() - t0) / n
    return dt * 1e6, dt * 1e9 / nodes


def main(argv=None):
    argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter).parse_args(argv)
    for name, make in [("a_fallbacks_101", tree_a), ("b_sequence_8", tree_b), ("c_reactive_101", tree_c)]:
        us, ns = measure(make)
        print(json.dumps({"tree": name, "py_trees": importlib.metadata.version("py_trees"), "us_per_tick": round(us, 2), "ns_per_node_tick": round(ns, 1)}))


if __name__ == "__main__":
    main()
