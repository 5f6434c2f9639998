#!/usr/bin/env python3
"""The mean of several policies as one ONNX model, for a `policy` leaf to run as one.

Each input is a model `arbor.training.train_bc` wrote (an `.onnx` with its `.norm.json`), observing the same
features. The mean reads the observation standardised by the first model's statistics (its
`.norm.json` is copied); a member standardised otherwise gets its own inputs back by an affine
map in front of its graph, x_i = x·(s_0/s_i) + (m_0 − m_i)/s_i. The graphs are joined side by side
(names prefixed `m0_`, `m1_`, …) and their `action` outputs averaged. Not part of CI (onnx).

    python -m arbor.training.mean_onnx data/defend4/round0.onnx data/defend4/round2.onnx -o models/defend.onnx
"""

import argparse
import json
import os
import sys

import numpy as np
import onnx
from onnx import compose, helper, numpy_helper

from arbor.training.dagger_defend import install_graph


def norm_of(path):
    return os.path.splitext(path)[0] + ".norm.json"


def renamed(info, name):
    """The type and shape of the graph input or output `info` under another name (not a copy:
    the members' value infos carry the exporter's metadata)."""
    t = info.type.tensor_type
    return helper.make_tensor_value_info(name, t.elem_type, [d.dim_value or d.dim_param for d in t.shape.dim])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("models", nargs="+", help="the models to average (.onnx, each with its .norm.json)")
    ap.add_argument("-o", "--out", required=True, help="the .onnx to write (with .data and .norm.json)")
    a = ap.parse_args(argv)
    if len(a.models) < 2:
        sys.exit("give two models or more")
    norms = [json.load(open(norm_of(p)))["observation"] for p in a.models]
    m0, s0 = np.asarray(norms[0]["mean"], np.float32), np.asarray(norms[0]["std"], np.float32)
    for p, n in zip(a.models[1:], norms[1:]):
        if len(n["mean"]) != len(m0):
            sys.exit(f"{norm_of(p)}: {len(n['mean'])} observation numbers, {norm_of(a.models[0])} has {len(m0)}")

    graphs = []
    for i, p in enumerate(a.models):
        m = onnx.load(p)
        inputs = [x.name for x in m.graph.input]
        outputs = [x.name for x in m.graph.output]
        if inputs != ["observation"] or outputs != ["action"]:
            sys.exit(f"{p}: expected one input `observation` and one output `action`, "
                     f"found {inputs} and {outputs}")
        graphs.append(compose.add_prefix(m, f"m{i}_"))
    merged = graphs[0]
    for g in graphs[1:]:
        merged = compose.merge_models(merged, g, io_map=[])
    # One input shared by all: each graph's prefixed input becomes an Identity of `observation`.
    g = merged.graph
    renames = [x.name for x in g.input]
    shared = renamed(g.input[0], "observation")
    del g.input[:]
    g.input.append(shared)
    nodes = []
    for i, (name, n) in enumerate(zip(renames, norms)):
        mi, si = np.asarray(n["mean"], np.float32), np.asarray(n["std"], np.float32)
        if np.array_equal(mi, m0) and np.array_equal(si, s0):
            nodes.append(helper.make_node("Identity", ["observation"], [name]))
            continue
        g.initializer.append(numpy_helper.from_array((s0 / si).reshape(1, -1), f"m{i}_restd_scale"))
        g.initializer.append(numpy_helper.from_array(((m0 - mi) / si).reshape(1, -1), f"m{i}_restd_shift"))
        nodes.append(helper.make_node("Mul", ["observation", f"m{i}_restd_scale"], [f"m{i}_restd"]))
        nodes.append(helper.make_node("Add", [f"m{i}_restd", f"m{i}_restd_shift"], [name]))
    actions = [x.name for x in g.output]
    nodes += list(g.node)
    nodes.append(helper.make_node("Sum", actions, ["action_sum"]))
    g.initializer.append(numpy_helper.from_array(np.array(1.0 / len(actions), np.float32), "mean_weight"))
    nodes.append(helper.make_node("Mul", ["action_sum", "mean_weight"], ["action"]))
    del g.node[:]
    g.node.extend(nodes)
    action = renamed(g.output[0], "action")
    del g.output[:]
    g.output.append(action)
    onnx.checker.check_model(merged)
    install_graph(merged, norm_of(a.models[0]), a.out)
    print(json.dumps({"model": a.out, "members": a.models}))


if __name__ == "__main__":
    main()
