#!/usr/bin/env python3
"""Runs every shipped tree with two builds of run-tree and compares their JSON reports.

A redesign must leave every result as it was: the same successes, failed episodes, per-leaf
table and mean simulated time, bit for bit. This runs each file of `trees/` with the old and
the new binary on the same episodes and seed, and prints, per tree, `same` or the fields that
differ. Wall time, threads and the binary's own paths are not compared.

    python3 tools/compare-builds/compare.py OLD_RUN_TREE NEW_RUN_TREE --old-root OLD_CHECKOUT \
        [--episodes 100] [--seed 11]

Each binary runs in its own checkout (the old one in --old-root, the new one here), so each
reads the trees, scenes and models it was built with: a redesign may change a file's form (a
scene's `kind:`) as long as what it runs stays the same. To make the old checkout:

    git worktree add /tmp/arbor-old <commit> && cd /tmp/arbor-old && cargo build --release

Trees whose `agent` leaf needs a model from outside (the `*_agent.yaml` trees) are run as the
binary runs them (their agent's default action); engine-only trees (`demo.yaml`) too. Exit 0
when every report is the same, 1 otherwise. Reports are kept in --out (default
target/compare-builds) for a closer look.
"""

import argparse
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
# Fields of a report that say how or where it was run, not what happened.
IGNORED = {"wall_s", "threads", "episodes_per_s", "elapsed_s", "wall_time_s", "tree", "file"}


def report(label, binary, root, tree, episodes, seed, out, extra):
    path = os.path.join(out, f"{os.path.basename(tree)}.{label}.json")
    cmd = [binary, tree, "--episodes", str(episodes), "--seed", str(seed), "--json", path] + extra
    r = subprocess.run(cmd, cwd=root, capture_output=True, text=True)
    if r.returncode not in (0, 1):
        return None, f"exit {r.returncode}: {r.stderr.strip()[-400:]}"
    with open(path) as f:
        return json.load(f), None


def strip(v):
    if isinstance(v, dict):
        return {k: strip(x) for k, x in v.items() if k not in IGNORED}
    if isinstance(v, list):
        return [strip(x) for x in v]
    return v


def differences(a, b, path=""):
    if type(a) is not type(b):
        return [f"{path or '.'}: {a!r} -> {b!r}"]
    if isinstance(a, dict):
        out = []
        for k in sorted(set(a) | set(b)):
            if k not in a or k not in b:
                out.append(f"{path}.{k}: {'absent' if k not in a else 'kept'} -> {'absent' if k not in b else 'added'}")
            else:
                out += differences(a[k], b[k], f"{path}.{k}")
        return out
    if isinstance(a, list):
        if len(a) != len(b):
            return [f"{path}: {len(a)} items -> {len(b)}"]
        out = []
        for i, (x, y) in enumerate(zip(a, b)):
            out += differences(x, y, f"{path}[{i}]")
        return out
    return [] if a == b else [f"{path}: {a!r} -> {b!r}"]


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("old")
    p.add_argument("new")
    p.add_argument("--old-root", default=ROOT, help="the checkout the old binary was built from")
    p.add_argument("--episodes", type=int, default=100)
    p.add_argument("--seed", type=int, default=11)
    p.add_argument("--trees", nargs="*", help="tree files (default: every file of trees/)")
    p.add_argument("--world", action="append", default=[], help="--world override for every run")
    p.add_argument("--out", default=os.path.join(ROOT, "target", "compare-builds"))
    a = p.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    trees = a.trees or sorted(
        os.path.join("trees", f) for f in os.listdir(os.path.join(ROOT, "trees")) if f.endswith(".yaml")
    )
    extra = [x for w in a.world for x in ("--world", w)]
    old, new = os.path.abspath(a.old), os.path.abspath(a.new)
    same = True
    for tree in trees:
        ra, ea = report("old", old, os.path.abspath(a.old_root), tree, a.episodes, a.seed, a.out, extra)
        rb, eb = report("new", new, ROOT, tree, a.episodes, a.seed, a.out, extra)
        if ea or eb:
            if ea and eb and ea.split(":")[0] == eb.split(":")[0]:
                print(f"{tree}: both refused ({ea.split(':')[0]})")
                continue
            same = False
            print(f"{tree}: old {ea or 'ran'}; new {eb or 'ran'}")
            continue
        d = differences(strip(ra), strip(rb))
        if d:
            same = False
            print(f"{tree}: {len(d)} differences")
            for line in d[:20]:
                print("   ", line)
        else:
            n = ra.get("episodes", a.episodes)
            print(f"{tree}: same ({ra.get('successes', '?')}/{n})")
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
