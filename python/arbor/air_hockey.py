"""arbor's hockey trees controlling the Air Hockey Challenge's own 3-DoF and 7-DoF envs, judged by its own checks.

    python -m arbor.air_hockey trees/hockey_hit.yaml --episodes 100 --seed 7 [--baseline] --json OUT

The challenge (github.com/AirHockeyChallenge/air_hockey_challenge, commit 973b654) is not in a
package registry: clone it and install it beside arbor (docs/worlds.md gives the commands; it
needs ``mushroom-rl`` 1.10, ``dm_control`` and ``mujoco``). The env is the challenge's own
``AirHockeyChallengeWrapper("3dof-hit" | "3dof-defend")`` for a tree on the planar arm's scene,
``"7dof-hit" | "7dof-defend" | "7dof-prepare"`` for one on the iiwa14's (a scene whose ``q0`` has
seven joints), at its defaults: its MuJoCo table at
1 ms steps, its start-state sampler, its action (interpolation order 3: the desired joint
positions and velocities at the end of each 20 ms, a cubic toward them, its feed-forward PD), its
500-step horizon. Each control period the observation goes through the scene file's
``outside:`` map into :class:`arbor.Controller`, which ticks the tree once and gives back the
action. As the challenge's own evaluation does, an episode ends when the env says it is
absorbing or at the horizon, succeeds if ``info["success"]`` holds at its last step, and
violates a constraint if any step's ``info["constraints_value"]`` has a value above 0; penalty
points are its own (``ee_constr`` 3, ``joint_pos_constr`` 2, ``joint_vel_constr`` 1, and the
computation time's). ``--baseline`` runs the challenge's own baseline agent on the same start
states in the same run. The report is ``run-tree``'s JSON (``run-tree merge`` joins shards).
"""
from __future__ import annotations

import argparse
import sys
import time
from typing import Any, Dict, List, Optional, Tuple

import numpy as np

from . import Controller
from .robosuite import _version, episode_seed, shard_bounds, shard_report, write_outputs

#: The outside scene file of each arm (relative to the repository), by its joints.
SCENES = {3: "scenes/air_hockey_challenge/3dof.yaml", 7: "scenes/air_hockey_challenge/7dof.yaml"}

#: The challenge's tasks of each arm.
TASKS = {3: ("hit", "defend"), 7: ("hit", "defend", "prepare")}

#: The challenge's constraint functions, by the name arbor's table gives the same constraint.
CONSTRAINTS = {
    "joint_pos_constr": "joint_position",
    "joint_vel_constr": "joint_velocity",
    "ee_constr": "ee_position",
    "link_constr": "link_position",
}

#: The challenge's penalty points (framework/evaluate_agent.py's PENALTY_POINTS).
PENALTY = {"ee_constr": 3, "joint_pos_constr": 2, "joint_vel_constr": 1, "link_constr": 3}

COMMIT = "973b6544ef029577b404c9dd70169c0d86b19175"


def make_env(task: str, dof: int = 3):
    """The challenge's ``<dof>dof-<task>`` env at its defaults."""
    try:
        from air_hockey_challenge.framework import AirHockeyChallengeWrapper
    except ImportError as e:  # pragma: no cover - depends on the user's install
        raise SystemExit(
            "the Air Hockey Challenge is not installed (it is not in a package registry): "
            "git clone https://github.com/AirHockeyChallenge/air_hockey_challenge && "
            f"git -C air_hockey_challenge checkout {COMMIT[:7]} && "
            "pip install mushroom-rl==1.10.2 dm_control==1.0.34 mujoco==3.3.7 && "
            f"pip install --no-deps -e air_hockey_challenge  ({e})"
        )
    try:
        return AirHockeyChallengeWrapper(f"{dof}dof-{task}")
    except ValueError as e:
        if "link_7.stl" in str(e):
            raise SystemExit(
                f"the challenge's 7-DoF model names a mesh its copy here lacks ({e}); the mesh is "
                "drawn only (no contact, no inertia): copy environments/data/iiwas/meshes/collision/link_7.stl "
                "to environments/data/iiwas/assets/link_7.stl in the challenge's checkout (docs/worlds.md)"
            )
        raise


def task_of(ctl_tree: str) -> Tuple[str, int]:
    """The tree's ``world: {task: ...}`` and its arm's joints (its scene's ``q0``; the planar
    arm's 3 when the scene does not say)."""
    import os

    import yaml

    with open(ctl_tree) as f:
        doc = yaml.safe_load(f)
    world = doc.get("world") or {}
    task = world.get("task", "hit")
    dof = 3
    if world.get("scene"):
        with open(os.path.join(os.path.dirname(ctl_tree), world["scene"])) as f:
            dof = len((yaml.safe_load(f) or {}).get("q0") or [0] * 3)
    if dof not in TASKS:
        raise SystemExit(f"{ctl_tree}: its scene's arm has {dof} joints; the challenge's arms have 3 or 7")
    if task not in TASKS[dof]:
        raise SystemExit(
            f"{ctl_tree}: world.task is `{task}`; the challenge's {dof}-DoF envs are {' and '.join(TASKS[dof])}"
        )
    return task, dof


def start(env, seed: int) -> np.ndarray:
    """The env's start state of episode seed ``seed``: its own sampler (numpy's global
    generator, as the challenge's evaluation seeds it) seeded with it."""
    np.random.seed(seed % (1 << 32))
    return env.reset()


class Judge:
    """An episode as the challenge's evaluation scores it."""

    def __init__(self) -> None:
        self.violated: Dict[str, bool] = {k: False for k in CONSTRAINTS}
        self.success = False
        self.steps = 0
        self.max_time = 0.0
        self.time_sum = 0.0

    def step(self, info: Dict[str, Any], computation_s: float) -> None:
        for k, v in info["constraints_value"].items():
            if k in self.violated and np.any(np.asarray(v) > 0):
                self.violated[k] = True
        self.success = bool(info["success"])
        self.steps += 1
        self.max_time = max(self.max_time, computation_s)
        self.time_sum += computation_s

    def violations(self) -> List[str]:
        return [CONSTRAINTS[k] for k, v in self.violated.items() if v]

    def penalty(self) -> float:
        p = float(sum(PENALTY[k] for k, v in self.violated.items() if v))
        mean = self.time_sum / max(self.steps, 1)
        if self.max_time > 0.2 or mean > 0.02:
            p += 2
        elif self.max_time > 0.1:
            p += 1
        elif self.max_time > 0.02:
            p += 0.5
        return p


def run_episode(env, policy, obs: np.ndarray) -> Tuple[Judge, Dict[str, Any]]:
    """One episode from ``obs`` with ``policy(obs) -> action (2, 3)``, as the challenge's core
    steps it: until the env is absorbing or at its horizon."""
    judge = Judge()
    info: Dict[str, Any] = {}
    for _ in range(env.info.horizon):
        t = time.perf_counter()
        action = policy(obs)
        spent = time.perf_counter() - t
        obs, _, absorbing, info = env.step(action)
        judge.step(info, spent)
        if absorbing:
            break
    return judge, {"obs": obs, "info": info}


def arbor_policy(ctl: Controller, dof: int):
    return lambda obs: ctl.act({"obs": obs}).reshape(2, dof)


def detail_of(task: str, end: Dict[str, Any], judge: Judge) -> str:
    p = end["obs"]
    x, y, vx = p[0] - 1.51, p[1], p[3]
    want = {
        "hit": "puck in the opponent's goal",
        "defend": "puck stopped at -0.8 < x <= -0.2, vx < 0.1",
        "prepare": "puck at -0.8 < x <= -0.2, |y| < 0.39105, vx < 0.1",
    }[task]
    return f"info['success'] at step {judge.steps} ({want}): puck at ({x:.3f}, {y:.3f}), vx {vx:.2f}"


def main(argv: Optional[List[str]] = None) -> int:
    p = argparse.ArgumentParser(prog="python -m arbor.air_hockey", description=__doc__.splitlines()[0])
    p.add_argument("tree")
    p.add_argument("--episodes", type=int, default=20)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--scene", help="the outside scene file (default: the challenge's for the tree's arm)")
    p.add_argument("--world", action="append", default=[], help="KEY=VALUE override of the scene, as run-tree's --world")
    p.add_argument("--shard", help="K/N: run only the K-th (from 0) of N blocks of the episodes")
    p.add_argument("--baseline", action="store_true", help="also run the challenge's baseline agent on the same start states")
    p.add_argument("--json", help="write the report here")
    p.add_argument("--tick-log", help="write the first episode's tick log (JSON lines) here")
    p.add_argument("--quiet", action="store_true")
    a = p.parse_args(argv)
    task, dof = task_of(a.tree)
    ctl = Controller(a.tree, a.scene or SCENES[dof], world=a.world, tick_log=bool(a.tick_log))
    env = make_env(task, dof)
    baseline = None
    if a.baseline:
        from baseline.baseline_agent.baseline_agent import build_agent

        baseline = build_agent(env.env_info)
    first, last = shard_bounds(a.episodes, a.shard)
    ours: List[Judge] = []
    theirs: List[Judge] = []
    for i in range(first, last):
        seed = episode_seed(a.seed, i)
        obs = start(env, seed)
        ctl.reset({"obs": obs}, seed=seed, episode=i)
        judge, end = run_episode(env, arbor_policy(ctl, dof), obs)
        ctl.close(judge.success, detail_of(task, end, judge), judge.violations())
        ours.append(judge)
        line = f"episode {i}: {'success' if judge.success else 'failure'}"
        if baseline is not None:
            obs = start(env, seed)
            baseline.reset()
            b, _ = run_episode(env, baseline.draw_action, obs)
            theirs.append(b)
            line += f", baseline {'success' if b.success else 'failure'}"
        if not a.quiet:
            wins = sum(j.success for j in ours)
            print(f"{line} ({wins}/{len(ours)})", file=sys.stderr)
    report = shard_report(ctl.report(a.seed), a.episodes, a.shard)
    report["conditions"] = {
        "air_hockey_challenge": COMMIT,
        "env": f"{dof}dof-{task}",
        "mujoco": _version("mujoco"),
        "mushroom_rl": _version("mushroom-rl"),
        "interpolation_order": 3,
        "horizon": int(env.info.horizon),
        "success": "info['success'] at the episode's last step",
    }
    report["challenge"] = summary(ours)
    if theirs:
        report["baseline"] = summary(theirs)
    write_outputs(ctl, report, a.json, a.tick_log, a.seed)
    for name, key in (("arbor", "challenge"), ("baseline", "baseline")):
        if key in report:
            s = report[key]
            print(f"{name}: {s['successes']}/{s['episodes']} success, violating episodes {s['violating_episodes']}, "
                  f"penalty {s['penalty_points']}, computation max {1e3 * s['computation_max_s']:.2f} ms")
    return 0


def summary(judges: List[Judge]) -> Dict[str, Any]:
    """The challenge's numbers for a run: successes, the episodes violating each constraint,
    penalty points, the computation time per step."""
    return {
        "episodes": len(judges),
        "successes": sum(j.success for j in judges),
        "success_rate": sum(j.success for j in judges) / max(len(judges), 1),
        "violating_episodes": {k: sum(j.violated[k] for j in judges) for k in CONSTRAINTS},
        "penalty_points": sum(j.penalty() for j in judges),
        "computation_max_s": max((j.max_time for j in judges), default=0.0),
        "computation_mean_s": sum(j.time_sum for j in judges) / max(sum(j.steps for j in judges), 1),
    }


if __name__ == "__main__":
    sys.exit(main())
