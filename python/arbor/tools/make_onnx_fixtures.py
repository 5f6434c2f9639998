#!/usr/bin/env python3
"""Writes the ONNX test fixtures CI reads without torch (python/requirements.txt has the tools).

tests/fixtures/onnx/:
  tiny_dynamo.onnx (+ .onnx.data)   a 5-32-4 network, torch.onnx.export(dynamo=True)
  tiny_torchscript.onnx             the same weights, the TorchScript exporter (dynamo=False)
  tiny.json                         64 inputs and onnxruntime's outputs for them
  no_sidecar.onnx                   a dynamo export whose .onnx.data is missing
  truncated.onnx                    the first 60 % of tiny_torchscript.onnx
  empty.onnx, not_onnx.onnx         a zero-byte file and a text file
  unsupported.onnx                  a valid model using an operator tract lacks
  nan.onnx, huge.onnx               actions the guard must refuse (NaN or -inf; 1000s)
tests/fixtures/policy/<name>.json:  for every models/<name>.onnx, 64 observations and the
                                    action onnxruntime computes, normalisation stats applied

    python -m arbor.tools.make_onnx_fixtures
"""

import argparse
import json
import os
import shutil

import numpy as np
import onnx
import onnxruntime as ort
import torch
from onnx import TensorProto, helper


def repo_root():
    """The arbor checkout: ``ARBOR_ROOT``, else the first folder holding ``Cargo.toml`` and
    ``robots/`` above this file or above the working directory. (Written here, not imported
    from the package, so this tool runs by its path without arbor installed.)"""
    if os.environ.get("ARBOR_ROOT"):
        return os.path.abspath(os.environ["ARBOR_ROOT"])
    for start in (os.path.dirname(os.path.abspath(__file__)), os.getcwd()):
        d = start
        while not (os.path.isfile(os.path.join(d, "Cargo.toml")) and os.path.isdir(os.path.join(d, "robots"))):
            if os.path.dirname(d) == d:
                break
            d = os.path.dirname(d)
        else:
            return d
    return os.getcwd()


ROOT = repo_root()
OUT = os.path.join(ROOT, "tests", "fixtures", "onnx")
POLICY = os.path.join(ROOT, "tests", "fixtures", "policy")


def run(path, x):
    s = ort.InferenceSession(path, providers=["CPUExecutionProvider"])
    return s.run(None, {s.get_inputs()[0].name: x})[0]


def tiny():
    torch.manual_seed(1)
    net = torch.nn.Sequential(torch.nn.Linear(5, 32), torch.nn.ReLU(), torch.nn.Linear(32, 4))
    net.eval()
    ex = torch.zeros(1, 5)
    dyn = os.path.join(OUT, "tiny_dynamo.onnx")
    torch.onnx.export(net, (ex,), dyn, dynamo=True, input_names=["observation"],
                      output_names=["action"], external_data=True)
    assert os.path.exists(dyn + ".data"), "the dynamo exporter wrote no sidecar"
    ts = os.path.join(OUT, "tiny_torchscript.onnx")
    torch.onnx.export(net, (ex,), ts, dynamo=False, input_names=["observation"],
                      output_names=["action"], dynamic_axes={"observation": {0: "batch"}})
    rng = np.random.default_rng(0)
    xs = rng.normal(size=(64, 5)).astype(np.float32)
    ys = np.concatenate([run(dyn, xs[i:i + 1]) for i in range(64)])
    ys_ts = np.concatenate([run(ts, xs[i:i + 1]) for i in range(64)])
    assert np.allclose(ys, ys_ts, rtol=1e-5, atol=1e-6)
    with open(os.path.join(OUT, "tiny.json"), "w") as f:
        json.dump({"inputs": xs.tolist(), "outputs": ys.tolist(), "runtime": f"onnxruntime {ort.__version__}"}, f)
    # The same export without its sidecar.
    nos = os.path.join(OUT, "no_sidecar.onnx")
    m = onnx.load(dyn, load_external_data=False)
    for t in m.graph.initializer:
        for e in t.external_data:
            if e.key == "location":
                e.value = "no_sidecar.onnx.data"
    onnx.save(m, nos)
    if os.path.exists(nos + ".data"):
        os.remove(nos + ".data")
    data = open(ts, "rb").read()
    open(os.path.join(OUT, "truncated.onnx"), "wb").write(data[: int(len(data) * 0.6)])
    open(os.path.join(OUT, "empty.onnx"), "wb").close()
    open(os.path.join(OUT, "not_onnx.onnx"), "w").write("this is a YAML file, not a model: {a: 1}\n")


def unsupported():
    # A real ONNX operator (opset 10) that tract does not implement.
    x = helper.make_tensor_value_info("observation", TensorProto.STRING, [1, 5])
    y = helper.make_tensor_value_info("action", TensorProto.STRING, [1, 5])
    node = helper.make_node("StringNormalizer", ["observation"], ["action"], case_change_action="LOWER")
    g = helper.make_graph([node], "unsupported", [x], [y])
    m = helper.make_model(g, opset_imports=[helper.make_opsetid("", 13)])
    m.ir_version = 8
    onnx.checker.check_model(m)
    onnx.save(m, os.path.join(OUT, "unsupported.onnx"))


def garbage():
    """Models whose actions the guard must refuse: NaN/-inf (log of x . -1) and out of range."""
    x = helper.make_tensor_value_info("observation", TensorProto.FLOAT, [1, 5])
    y = helper.make_tensor_value_info("action", TensorProto.FLOAT, [1, 4])
    for name, w, op in [("nan", -1.0, "Log"), ("huge", 1000.0, "Identity")]:
        W = helper.make_tensor("W", TensorProto.FLOAT, [5, 4], [w] * 20)
        B = helper.make_tensor("B", TensorProto.FLOAT, [1, 4], [1000.0 if name == "huge" else 0.0] * 4)
        nodes = [helper.make_node("MatMul", ["observation", "W"], ["m"]),
                 helper.make_node("Add", ["m", "B"], ["a"]),
                 helper.make_node(op, ["a"], ["action"])]
        g = helper.make_graph(nodes, name, [x], [y], initializer=[W, B])
        m = helper.make_model(g, opset_imports=[helper.make_opsetid("", 13)])
        m.ir_version = 8
        onnx.checker.check_model(m)
        onnx.save(m, os.path.join(OUT, f"{name}.onnx"))


def policies():
    os.makedirs(POLICY, exist_ok=True)
    models = os.path.join(ROOT, "models")
    for name in sorted(os.listdir(models)):
        if not name.endswith(".onnx"):
            continue
        path = os.path.join(models, name)
        stem = name[:-5]
        norm_path = os.path.join(models, stem + ".norm.json")
        norm = json.load(open(norm_path)) if os.path.exists(norm_path) else {}
        s = ort.InferenceSession(path, providers=["CPUExecutionProvider"])
        width = s.get_inputs()[0].shape[1]
        rng = np.random.default_rng(0)
        obs_stats = norm.get("observation")
        if obs_stats:
            mean, std = np.array(obs_stats["mean"], np.float32), np.array(obs_stats["std"], np.float32)
        else:
            mean, std = np.zeros(width, np.float32), np.ones(width, np.float32)
        # Observations spread around the training data, as the leaf would see them.
        xs = (mean + std * rng.normal(size=(64, width))).astype(np.float32)
        outs = []
        for x in xs:
            xn = ((x - mean) / std).astype(np.float32)[None, :]
            y = s.run(None, {s.get_inputs()[0].name: xn})[0][0]
            act = norm.get("action")
            if act:
                y = y * np.array(act["std"], np.float32) + np.array(act["mean"], np.float32)
            outs.append(y.astype(np.float32).tolist())
        with open(os.path.join(POLICY, stem + ".json"), "w") as f:
            json.dump({"model": f"models/{name}", "inputs": xs.tolist(), "outputs": outs,
                       "runtime": f"onnxruntime {ort.__version__}"}, f)
        print(f"{path}: {len(xs)} cases")


def main(argv=None):
    argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter).parse_args(argv)
    if os.path.isdir(OUT):
        shutil.rmtree(OUT)
    os.makedirs(OUT)
    tiny()
    unsupported()
    garbage()
    policies()


if __name__ == "__main__":
    main()
