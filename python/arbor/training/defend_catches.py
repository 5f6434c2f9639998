#!/usr/bin/env python3
"""How the defend meets the puck: each episode's first mallet contact in recordings of a defend
tree (`run-tree TREE --record DIR --record-all`), measured from the recorded observations.

For the first period whose step changes the puck's velocity by more than 0.2 m/s with the
mallet within 1.5 cm of contact, it takes the incoming puck velocity v (speed s, direction d)
and the measured mallet velocity u, and reports per recording, by success and by incoming speed:

- `dv`: u·d − e/(1+e)·s, how far the mallet's speed along the puck's line was from the one
  that stops the puck (the mallet restitution e = 0.43 of scenes/hockey.yaml);
- `offset`: the mallet centre's distance across the puck's line, m (a frictionless contact keeps
  the puck's speed across the line of centres: an offset b leaves about b/0.08 of it);
- `accel`: the mallet's acceleration along d over the contact's two periods, m/s² (a catch
  timed as planned has it held at the catching velocity: near 0);
- `after`: the puck's speed in the period after the contact;
- `no contact`: episodes where the mallet never touched the puck.

    python -m arbor.training.defend_catches data/learned data/expert --label learned expert \\
        --json docs/defend/catches.json -o docs/defend/catches.png
"""

import argparse
import json
import os
import sys

import numpy as np

from arbor.training._run import ROOT
from arbor.training.train_bc import load_frames


def scene_value(key, scene=os.path.join(ROOT, "scenes", "hockey.yaml")):
    """A top-level number of the hockey scene (`key: value  # comment`)."""
    for line in open(scene):
        name, sep, rest = line.partition(":")
        if sep and name.strip() == key:
            return float(rest.split("#")[0])
    sys.exit(f"{scene}: no `{key}`")


E = scene_value("mallet_restitution")
CONTACT_M = scene_value("mallet_radius") + scene_value("puck_radius")
BINS = [(0.0, 1.5), (1.5, 2.5), (2.5, 9.0)]


def episodes(path):
    """Per episode: its success and the puck's and mallet's positions and velocities, and the
    recording's control period."""
    import pyarrow.parquet as pq

    cols, _ = load_frames(path)
    dt = 1.0 / json.load(open(os.path.join(path, "meta", "info.json")))["fps"]
    meta = pq.read_table(os.path.join(path, "meta", "episodes", "chunk-000", "file-000.parquet"))
    success = dict(zip(meta.column("episode_index").to_pylist(), meta.column("success").to_pylist()))
    ep = cols["episode_index"]
    for i in np.unique(ep):
        m = ep == i
        yield (bool(success[int(i)]), dt, cols["observation.puck_position"][m],
               cols["observation.puck_velocity"][m], cols["observation.mallet_position"][m],
               cols["observation.mallet_velocity"][m])


def first_contact(dt, pp, pv, mp, mv):
    """The first period whose step the mallet changed the puck's velocity in: a jump of more
    than 0.2 m/s with the mallet within a period's closing of contact (4 cm), or the last
    recorded period when the episode ended in that step with the mallet there (a stopped puck
    ends it)."""
    gap = np.linalg.norm(pp - mp, axis=1) - CONTACT_M
    jump = np.linalg.norm(np.diff(pv, axis=0), axis=1)
    last = len(pp) - 1
    ks = [k for k in range(1, last) if jump[k] > 0.2 and gap[k] < 0.04]
    if not ks and last >= 1 and gap[last] < 0.04:
        ks = [last]
    for k in ks:
        v = pv[k]
        s = np.linalg.norm(v)
        if s < 0.1:
            continue
        d = v / s
        after = mv[min(k + 1, last)]
        off = mp[k] - pp[k]
        return {"speed": float(s), "dv": float(mv[k] @ d - E / (1 + E) * s),
                "offset": float(d[0] * off[1] - d[1] * off[0]),
                "accel": float((after - mv[k - 1]) @ d / ((min(k + 1, last) - k + 1) * dt)),
                "after": float(np.linalg.norm(pv[k + 1])) if k < last else None}
    return None


def summary(rows):
    if not rows:
        return {"n": 0}
    a = lambda k: np.array([r[k] for r in rows])  # noqa: E731
    return {"n": len(rows), "dv_median": float(np.median(a("dv"))),
            "abs_dv_median": float(np.median(np.abs(a("dv")))),
            "abs_accel_median": float(np.median(np.abs(a("accel")))),
            "abs_offset_median": float(np.median(np.abs(a("offset")))),
            "after_median": (float(np.median([r["after"] for r in rows if r["after"] is not None]))
                             if any(r["after"] is not None for r in rows) else None)}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("recordings", nargs="+")
    ap.add_argument("--label", nargs="+", required=True)
    ap.add_argument("--json", default=None)
    ap.add_argument("-o", "--out", default=None, help="PNG: dv and offset against incoming speed, by outcome")
    a = ap.parse_args(argv)
    if len(a.label) != len(a.recordings):
        sys.exit("--label: one per recording")
    report, points = {}, {}
    for label, path in zip(a.label, a.recordings):
        rows, misses = [], {True: 0, False: 0}
        for ok, *obs in episodes(path):
            c = first_contact(*obs)
            if c is None:
                misses[ok] += 1
            else:
                rows.append({**c, "success": ok})
        r = {"episodes": len(rows) + sum(misses.values()),
             "no_contact": {"success": misses[True], "failure": misses[False]}}
        for ok in (True, False):
            for lo, hi in BINS:
                sel = [x for x in rows if x["success"] == ok and lo <= x["speed"] < hi]
                r[f"{'success' if ok else 'failure'} {lo}-{hi} m/s"] = summary(sel)
        report[label] = r
        points[label] = rows
        print(json.dumps({label: r}, indent=1))
    if a.json:
        with open(a.json + ".tmp", "w") as f:
            json.dump(report, f, indent=1)
        os.replace(a.json + ".tmp", a.json)
    if a.out:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, axes = plt.subplots(2, len(points), figsize=(6 * len(points), 8), sharey="row",
                                 squeeze=False)
        for j, (label, rows) in enumerate(points.items()):
            for i, (key, scale, name) in enumerate((
                    ("dv", 1.0, "speed along the puck's line − stopping speed, m/s"),
                    ("offset", 1000.0, "mallet centre across the puck's line, mm"))):
                ax = axes[i][j]
                for ok, colour, what in ((True, "tab:green", "stopped"), (False, "tab:red", "not stopped")):
                    sel = [x for x in rows if x["success"] == ok]
                    ax.scatter([x["speed"] for x in sel], [scale * x[key] for x in sel], s=4, alpha=0.5,
                               color=colour, label=f"{what} ({len(sel)})")
                ax.axhline(0.0, color="k", lw=0.8)
                ax.set_title(f"{label}: first contact")
                ax.set_xlabel("incoming puck speed, m/s")
                ax.legend(loc="upper left")
                if j == 0:
                    ax.set_ylabel(name)
        axes[0][0].set_ylim(-1.0, 1.0)
        axes[1][0].set_ylim(-40, 40)
        fig.tight_layout()
        fig.savefig(a.out + ".tmp.png", dpi=110)
        os.replace(a.out + ".tmp.png", a.out)


if __name__ == "__main__":
    main()
