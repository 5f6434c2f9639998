#!/usr/bin/env python3
"""Opens an arbor recording the way LeRobot v3.0 does, with pyarrow and numpy alone, and checks
what LeRobot relies on. Prints a JSON summary; exits non-zero naming the first problem.

    python -m arbor.training.check_dataset DIR          # a LeRobot v3.0 folder
    python -m arbor.training.check_dataset FILE.npz     # the --format npz file
    python -m arbor.training.check_dataset DIR --lerobot   # also load it with lerobot's LeRobotDataset

It imports nothing of arbor (numpy and pyarrow only), so it also runs by its path without the
package installed: `python python/arbor/training/check_dataset.py DIR` (tests/dataset.rs).
"""

import json
import os
import sys

import numpy as np


def fail(msg):
    sys.exit(f"check_dataset: {msg}")


def arrow_type_for(ft):
    import pyarrow as pa

    dtype = {"float32": pa.float32(), "int64": pa.int64(), "bool": pa.bool_()}[ft["dtype"]]
    shape = ft["shape"]
    if list(shape) == [1]:
        return dtype
    return pa.list_(dtype, shape[0])


def check_lerobot(root):
    import pyarrow.parquet as pq

    info = json.load(open(os.path.join(root, "meta", "info.json")))
    if info["codebase_version"] != "v3.0":
        fail(f"codebase_version {info['codebase_version']}")
    for key in ["timestamp", "frame_index", "episode_index", "index", "task_index"]:
        if key not in info["features"]:
            fail(f"info.json lacks the default feature {key}")
    path = os.path.join(root, info["data_path"].format(chunk_index=0, file_index=0))
    data = pq.read_table(path)
    # LeRobot casts the table to the features of info.json: every column must have that type.
    for name, ft in info["features"].items():
        if name not in data.column_names:
            fail(f"{path} lacks column {name}")
        want = arrow_type_for(ft)
        got = data.schema.field(name).type
        if not got.equals(want):
            fail(f"{name}: parquet type {got}, info.json says {want}")
        if ft["shape"] != [1] and ft.get("names") is not None and len(ft["names"]) != ft["shape"][0]:
            fail(f"{name}: {len(ft['names'])} names for shape {ft['shape']}")
    if data.num_rows != info["total_frames"]:
        fail(f"{data.num_rows} rows, total_frames {info['total_frames']}")
    index = data.column("index").to_numpy()
    if not np.array_equal(index, np.arange(len(index))):
        fail("index is not 0..total_frames")
    ep_col = data.column("episode_index").to_numpy()
    frame = data.column("frame_index").to_numpy()
    ts = data.column("timestamp").to_numpy()

    episodes = pq.read_table(os.path.join(root, "meta", "episodes", "chunk-000", "file-000.parquet"))
    if episodes.num_rows != info["total_episodes"]:
        fail(f"{episodes.num_rows} episode rows, total_episodes {info['total_episodes']}")
    e = {c: episodes.column(c).to_pylist() for c in episodes.column_names}
    for col in ["episode_index", "tasks", "length", "data/chunk_index", "data/file_index",
                "dataset_from_index", "dataset_to_index", "meta/episodes/chunk_index",
                "meta/episodes/file_index"]:
        if col not in e:
            fail(f"episodes lack column {col}")
    for i in range(episodes.num_rows):
        a, b = e["dataset_from_index"][i], e["dataset_to_index"][i]
        if b - a != e["length"][i] or not np.all(ep_col[a:b] == e["episode_index"][i]):
            fail(f"episode {i}: rows {a}..{b} do not hold it")
        if not np.array_equal(frame[a:b], np.arange(b - a)):
            fail(f"episode {i}: frame_index is not 0..length")
        dt = np.diff(ts[a:b])
        if len(dt) and not np.allclose(dt, 1.0 / info["fps"], atol=1e-4):
            fail(f"episode {i}: timestamps are not spaced 1/fps")

    tasks = pq.read_table(os.path.join(root, "meta", "tasks.parquet"))
    pandas_meta = json.loads(tasks.schema.metadata[b"pandas"])
    if pandas_meta["index_columns"] != ["task"]:
        fail("tasks.parquet is not indexed by task, as pandas.read_parquet must see it")
    task_index = tasks.column("task_index").to_numpy()
    if not np.array_equal(np.sort(task_index), np.arange(info["total_tasks"])):
        fail("task_index of tasks.parquet is not 0..total_tasks")
    used = np.unique(data.column("task_index").to_numpy())
    if used.max(initial=-1) >= info["total_tasks"]:
        fail("a frame names a task tasks.parquet lacks")

    stats = json.load(open(os.path.join(root, "meta", "stats.json")))
    for name, ft in info["features"].items():
        s = stats.get(name)
        if s is None:
            fail(f"stats.json lacks {name}")
        for k in ["min", "max", "mean", "std", "count"]:
            if k not in s:
                fail(f"stats.json {name} lacks {k}")
        if len(s["mean"]) != ft["shape"][0]:
            fail(f"stats.json {name}: {len(s['mean'])} means for shape {ft['shape']}")
    width = info["features"]["action"]["shape"][0]
    action = data.column("action").combine_chunks().flatten().to_numpy().reshape(-1, width)
    if data.num_rows and not np.allclose(action.mean(0), stats["action"]["mean"], atol=1e-4):
        fail("stats.json action mean is not the data's")
    return {
        "episodes": episodes.num_rows,
        "frames": data.num_rows,
        "tasks": tasks.column("task").to_pylist(),
        "features": sorted(info["features"]),
        "success": e.get("success"),
        "seed": [str(s) for s in e.get("seed", [])],
    }


def check_npz(path):
    z = np.load(path)
    n = len(z["index"])
    for k in z.files:
        if k.startswith("observation.") or k == "action":
            if z[k].shape[0] != n or z[k].dtype != np.float32:
                fail(f"{k}: shape {z[k].shape} dtype {z[k].dtype}")
    if not np.array_equal(z["index"], np.arange(n)):
        fail("index is not 0..frames")
    if z["episode_length"].sum() != n:
        fail("episode lengths do not add up to the frames")
    return {"episodes": len(z["episode_length"]), "frames": n, "tasks": [str(t) for t in z["tasks"]],
            "features": sorted(k for k in z.files), "success": z["episode_success"].tolist(),
            "seed": [str(s) for s in z["episode_seed"]]}


def check_with_lerobot(root):
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    ds = LeRobotDataset(repo_id="arbor/local", root=root)
    item = ds[0]
    return {"lerobot_frames": len(ds), "lerobot_keys": sorted(item.keys())}


def main(argv=None):
    argv = sys.argv[1:] if argv is None else list(argv)
    if len(argv) < 1 or argv[0] in ("-h", "--help"):
        fail(__doc__)
    path = argv[0]
    out = check_npz(path) if path.endswith(".npz") else check_lerobot(path)
    if "--lerobot" in argv[1:]:
        out.update(check_with_lerobot(path))
    print(json.dumps(out))


if __name__ == "__main__":
    main()
