#!/usr/bin/env python3
"""Writes the seed corpora under fuzz/corpus/<target>/ from the shipped files (no dependencies).

    python3 fuzz/seeds.py

tree     trees/*.yaml and tests/bad/*.yaml, as trees/fuzz.yaml of a scratch copy of trees/
scene    scenes/*.yaml, some with `--world` override lines (the README's and docs' overrides)
urdf     robots/*.urdf and tests/urdf/*.urdf
onnx     models/*.onnx and tests/fixtures/onnx/*.onnx with their .onnx.data and .norm.json,
         framed as fuzz_targets/onnx.rs reads them; external-data locations renamed to
         m.onnx.data, the name the target writes the sidecar under
ticklog  the docs' tick log and a few hand-written ones, single and paired (NUL between)
"""

import glob
import json
import os
import shutil
import struct

FUZZ = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(FUZZ)
CORPUS = os.path.join(FUZZ, "corpus")


def write(target, name, data):
    d = os.path.join(CORPUS, target)
    os.makedirs(d, exist_ok=True)
    if isinstance(data, str):
        data = data.encode()
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


def read(path):
    with open(os.path.join(ROOT, path), "rb") as f:
        return f.read()


# --- protobuf, just enough to rename an ONNX model's external-data location ---

def varint(b, i):
    v, s = 0, 0
    while True:
        c = b[i]
        i += 1
        v |= (c & 0x7F) << s
        s += 7
        if c < 0x80:
            return v, i


def enc_varint(v):
    out = bytearray()
    while True:
        c = v & 0x7F
        v >>= 7
        if v:
            out.append(c | 0x80)
        else:
            out.append(c)
            return bytes(out)


def fields(b):
    i, out = 0, []
    while i < len(b):
        key, i = varint(b, i)
        f, wt = key >> 3, key & 7
        if wt == 0:
            v, j = varint(b, i)
            out.append((key, b[i:j]))
            i = j
        elif wt == 1:
            out.append((key, b[i:i + 8]))
            i += 8
        elif wt == 5:
            out.append((key, b[i:i + 4]))
            i += 4
        elif wt == 2:
            n, i = varint(b, i)
            out.append((key, b[i:i + n]))
            i += n
        else:
            raise ValueError(f"wire type {wt}")
    return out


def join(fs):
    out = bytearray()
    for key, v in fs:
        out += enc_varint(key)
        if key & 7 == 2:
            out += enc_varint(len(v))
        out += v
    return bytes(out)


def rename(model, new):
    """ModelProto.graph(7).initializer(5).external_data(13) entries with key `location`."""
    def entry(b):
        fs = fields(b)
        if any(k >> 3 == 1 and v == b"location" for k, v in fs):
            fs = [(k, new if k >> 3 == 2 else v) for k, v in fs]
        return join(fs)

    def tensor(b):
        return join([(k, entry(v) if k >> 3 == 13 and k & 7 == 2 else v) for k, v in fields(b)])

    def graph(b):
        return join([(k, tensor(v) if k >> 3 == 5 and k & 7 == 2 else v) for k, v in fields(b)])

    return join([(k, graph(v) if k >> 3 == 7 and k & 7 == 2 else v) for k, v in fields(model)])


def frame(inputs, outputs, onnx, data, norm):
    flags = (1 if data is not None else 0) | (2 if norm is not None else 0)
    data = data or b""
    return (bytes([inputs, outputs, flags]) + struct.pack("<I", len(onnx)) + onnx
            + struct.pack("<I", len(data)) + data + (norm or b""))


def main():
    if os.path.isdir(CORPUS):
        shutil.rmtree(CORPUS)

    for p in sorted(glob.glob(os.path.join(ROOT, "trees", "*.yaml"))):
        write("tree", os.path.basename(p), read(p))
    for p in sorted(glob.glob(os.path.join(ROOT, "tests", "bad", "*.yaml"))):
        write("tree", "bad_" + os.path.basename(p), read(p))
    write("tree", "self_include.yaml", "version: 1\ninclude: [fuzz.yaml]\ntree:\n  always_success: {}\n")
    # The regressions (tests/fuzz_regressions.rs), so the fuzzer starts from them.
    write("tree", "include_dev_zero.yaml", "version: 1\ninclude: [/dev/zero]\ntree:\n  always_success: {}\n")

    overrides = {
        "stack.yaml": ["placement.range_m=0.15", "robot.osc.kp=1500", "horizon=300"],
        "hockey.yaml": ["serves=5", "puck_radius=0.04"],
        "tower3.yaml": ["objects.cubeC=~"],
        "bin.yaml": ["robot.urdf=../robots/panda.urdf"],
    }
    for p in sorted(glob.glob(os.path.join(ROOT, "scenes", "*.yaml"))):
        name = os.path.basename(p)
        src = read(p).decode()
        write("scene", name, src)
        if name in overrides:
            write("scene", "world_" + name, src.rstrip("\n") + "\n--world\n" + "\n".join(overrides[name]) + "\n")
    write("scene", "base_only.yaml", "scene: stack.yaml\n--world\nplacement.range_m=0.1\n")
    write("scene", "hockey_base.yaml", "scene: hockey.yaml\nserves: 3\n")
    write("scene", "scene_dev_zero.yaml", "scene: /dev/zero\n")

    for p in sorted(glob.glob(os.path.join(ROOT, "robots", "*.urdf")) + glob.glob(os.path.join(ROOT, "tests", "urdf", "*.urdf"))):
        write("urdf", os.path.basename(p), read(p))

    # Observation widths from the stats; both worlds' actions have 4 components.
    for m in ["models/pick.onnx", "models/place.onnx", "models/hit.onnx"]:
        norm = read(m[:-len(".onnx")] + ".norm.json")
        i, o = len(json.loads(norm)["observation"]["mean"]), 4
        onnx = rename(read(m), b"m.onnx.data")
        data = read(m + ".data")
        base = os.path.basename(m)[:-5]
        write("onnx", base, frame(i, o, onnx, data, norm))
        if base != "hit":  # 73 KB of weights: one seed of it is enough
            write("onnx", base + "_no_norm", frame(i, o, onnx, data, None))
            write("onnx", base + "_no_sidecar", frame(i, o, onnx, None, norm))
    fx = "tests/fixtures/onnx/"
    write("onnx", "tiny_dynamo", frame(5, 4, rename(read(fx + "tiny_dynamo.onnx"), b"m.onnx.data"), read(fx + "tiny_dynamo.onnx.data"), None))
    write("onnx", "tiny_torchscript", frame(5, 4, read(fx + "tiny_torchscript.onnx"), None, None))
    write("onnx", "tiny_torchscript_norm", frame(5, 4, read(fx + "tiny_torchscript.onnx"), None,
          b'{"observation":{"mean":[0,0,0,0,0],"std":[1,0,2,1,1]},"action":{"mean":[1,2,3,4],"std":[1,1,0,1]}}'))
    unknown = bytearray(read(fx + "huge.onnx"))  # its graph output renamed: no node makes it
    at = unknown.find(b"b\x18\n\x06action")
    unknown[at + 9] = ord("M")
    write("onnx", "output_unknown", frame(5, 4, bytes(unknown), None, None))
    for f in ["nan.onnx", "huge.onnx", "unsupported.onnx", "truncated.onnx", "not_onnx.onnx", "no_sidecar.onnx"]:
        write("onnx", f[:-5], frame(5, 4, read(fx + f), None, None))

    log = read("docs/recordings.md").decode()
    doc = "\n".join(l for l in log.splitlines() if l.startswith('{"arbor_tick_log"') or l.startswith('{"tick"')) + "\n"
    write("ticklog", "docs.jsonl", doc)
    hdr = '{"arbor_tick_log":1,"tree":"trees/demo.yaml","seed":0,"episode":3,"world":["horizon=10"]}\n'
    engine = hdr + "".join(
        f'{{"tick":{t},"t_s":{t / 20},"node":"tree/sequence[{t % 3}]","from":"idle","to":"running"}}\n'
        for t in range(1, 6))
    write("ticklog", "engine.jsonl", engine)
    hashed = hdr + "".join(
        f'{{"tick":{t},"t_s":{t / 20},"obs":{{"joints":"{t:016x}","cubeA":"{t * 7:016x}"}},"cmd":"{t * 3:016x}"}}\n'
        f'{{"tick":{t},"t_s":{t / 20},"node":"tree/sequence[0]/pick","from":"running","to":"success"}}\n'
        for t in range(1, 5))
    write("ticklog", "hashed.jsonl", hashed)
    write("ticklog", "pair_same.jsonl", hashed + "\0" + hashed)
    write("ticklog", "pair_diff.jsonl", hashed + "\0" + hashed.replace('"cmd":"0000000000000009"', '"cmd":"0000000000000008"'))
    write("ticklog", "pair_short.jsonl", doc + "\0" + hashed)
    write("ticklog", "header_only.jsonl", hdr)
    write("ticklog", "empty.jsonl", "")


if __name__ == "__main__":
    main()
