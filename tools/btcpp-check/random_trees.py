#!/usr/bin/env python3
"""Writes tests/btcpp/random_NN.yaml: seeded random engine-only trees mixing every control node,
for tools/btcpp-check/run.sh to run in BehaviorTree.CPP and tests/btcpp.rs to compare.

Two rules keep them inside what BT.CPP defines:
- a reactive node's children before its last finish in the tick they start (BT.CPP throws when
  two children of one reactive node run);
- timeouts and delays end half a period off a tick, so no timer is near a tick of the driver;
and one keeps them off the one difference arbor keeps on purpose (docs/trees.md): an
if_then_else has its else branch.

usage: python3 tools/btcpp-check/random_trees.py [COUNT] [SEED]
"""
import random
import sys
from pathlib import Path

PERIOD = 0.05


def instant(r, depth):
    """A subtree that finishes in the tick it starts."""
    if depth <= 0 or r.random() < 0.5:
        return r.choice(["always_success", "always_failure"])
    k = r.choice(["inverter", "force_success", "force_failure", "sequence", "fallback"])
    if k in ("sequence", "fallback"):
        return {k: [instant(r, depth - 1) for _ in range(r.randint(1, 3))]}
    return {k: instant(r, depth - 1)}


def node(r, depth):
    if depth <= 0 or r.random() < 0.3:
        u = r.random()
        if u < 0.5:
            return {"wait": {"seconds": round(PERIOD * r.randint(1, 4), 2)}}
        return r.choice(["always_success", "always_failure"])
    k = r.choice([
        "sequence", "fallback", "parallel", "reactive_sequence", "reactive_fallback",
        "if_then_else", "while_do_else", "inverter", "force_success", "force_failure",
        "retry", "repeat", "run_once", "timeout", "delay", "keep_running_until_failure",
    ])
    d = depth - 1
    if k in ("sequence", "fallback"):
        return {k: [node(r, d) for _ in range(r.randint(1, 4))]}
    if k in ("reactive_sequence", "reactive_fallback"):
        kids = [instant(r, 2) for _ in range(r.randint(0, 2))]
        return {k: kids + [node(r, d)]}
    if k == "parallel":
        n = r.randint(1, 4)
        return {k: {"success": r.choice([-1, 1, n]), "failure": r.choice([-1, 1, n]),
                    "children": [node(r, d) for _ in range(n)]}}
    if k == "if_then_else":
        return {k: [node(r, d) for _ in range(3)]}
    if k == "while_do_else":
        return {k: [node(r, d) for _ in range(r.randint(2, 3))]}
    if k in ("retry", "repeat"):
        return {k: {"n": r.randint(1, 3), "child": node(r, d)}}
    if k in ("timeout", "delay"):
        # Offset by half a period: a deadline never falls on a tick.
        secs = round(PERIOD * r.randint(1, 6) + PERIOD / 2, 3)
        return {k: {"seconds": secs, "child": node(r, d)}}
    if k == "keep_running_until_failure":
        # Bounded: a child that never fails would run forever.
        return {"timeout": {"seconds": round(PERIOD * r.randint(2, 8) + PERIOD / 2, 3),
                            "child": {k: node(r, d)}}}
    return {k: node(r, d)}


def dump(v, ind):
    pad = "  " * ind
    if isinstance(v, str):
        return f"{pad}{v}\n"
    if isinstance(v, list):
        out = ""
        for x in v:
            body = dump(x, ind + 1)
            out += f"{pad}- {body.lstrip()}"
        return out
    out = ""
    for k, x in v.items():
        if isinstance(x, (int, float)):
            out += f"{pad}{k}: {x}\n"
        elif isinstance(x, str):
            out += f"{pad}{k}:\n{pad}  {x}\n"
        else:
            out += f"{pad}{k}:\n{dump(x, ind + 1)}"
    return out


def main():
    count = int(sys.argv[1]) if len(sys.argv) > 1 else 32
    seed = int(sys.argv[2]) if len(sys.argv) > 2 else 17
    out = Path(__file__).resolve().parents[2] / "tests" / "btcpp"
    r = random.Random(seed)
    for i in range(1, count + 1):
        # Each part forced to succeed, so every part runs whatever the one before it did.
        tree = {"sequence": [{"force_success": node(r, 4)} for _ in range(r.randint(2, 4))]}
        text = (f"# Engine-only, random (tools/btcpp-check/random_trees.py {count} {seed}, #{i}):\n"
                f"# checked against BehaviorTree.CPP by tests/btcpp.rs.\n"
                f"version: 1\nrate_hz: 20\ntree:\n{dump(tree, 1)}")
        (out / f"random_{i:02}.yaml").write_text(text)


if __name__ == "__main__":
    main()
