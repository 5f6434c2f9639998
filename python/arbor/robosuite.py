"""arbor's trees controlling robosuite's own Stack, judged by robosuite's own success check.

    python -m arbor.robosuite trees/stack.yaml --episodes 100 --seed 7 [--range 0.15]
        [--robot Sawyer|Panda] [--scene scenes/robosuite/stack.yaml] --json OUT
        [--record DIR [--record-all] [--expert TREE [--expert-mix β]] [--max-steps N]]

robosuite 1.5.2 with MuJoCo 3.3.7 (``pip install robosuite==1.5.2 mujoco==3.3.7 "numpy<2"``).
The env is robosuite's ``Stack``: its robot, its placement sampler (±0.08 m by default, ``--range``
widens it to seed 001's ±0.15 m), its physics (2 ms MuJoCo steps), its OSC_POSE controller at
its default gains (kp 150, damping ratio 1), ``control_freq=20``, ``horizon=1000``, cameras and
renderers off. Each control period the observation goes through the scene file's ``outside:``
map into :class:`arbor.Controller`, which ticks the tree once and gives back OSC_POSE's action.
An episode succeeds when ``env._check_success()`` holds after any step (the env's own referee:
cubeA lifted, touching cubeB, not grasped); it ends there, at the horizon, or 2 s after the tree
has finished without success. The report is ``run-tree``'s JSON (``run-tree merge`` joins
shards), with the conditions and arbor's own cost per period beside robosuite's ``env.step``.

The one setting that differs from ``suite.make``'s defaults is ``hard_reset=False`` (the model
is not recompiled between episodes; the physics is the same).
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import time
from typing import Any, Dict, List, Optional

import numpy as np

from . import Controller

HERE = os.path.dirname(os.path.abspath(__file__))

#: The scene file for each robot, relative to the repository (or installed package data).
SCENES = {
    ("Sawyer", "command"): "scenes/robosuite/stack.yaml",
    ("Panda", "command"): "scenes/robosuite/panda_stack.yaml",
    ("Sawyer", "torque"): "scenes/robosuite/stack_torque.yaml",
    ("Panda", "torque"): "scenes/robosuite/panda_stack_torque.yaml",
}

#: Control periods a finished tree is given for robosuite's check to hold before the episode
#: counts as failed (2 s at 20 Hz): a release settles in well under that.
AFTER_TREE = 40


def episode_seed(seed: int, k: int) -> int:
    """Episode ``k``'s own seed in a run seeded ``seed``: ``arbor::run::episode_seed``
    (SplitMix64 of both), so the report's seeds are the ones ``run-tree`` would give."""
    m = (1 << 64) - 1
    z = (seed ^ ((k * 0x9E3779B97F4A7C15) & m)) & m
    z = (z + 0x9E3779B97F4A7C15) & m
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & m
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & m
    return z ^ (z >> 31)


def make_env(robot: str = "Sawyer", range_m: float = 0.08, level: str = "command", seed: int = 0):
    """robosuite's Stack as the module docstring states it."""
    import logging

    import robosuite as suite
    from robosuite.controllers import load_composite_controller_config
    from robosuite.utils.log_utils import ROBOSUITE_DEFAULT_LOGGER

    # robosuite warns at every reset of the controller parts a Sawyer or a Panda lacks.
    ROBOSUITE_DEFAULT_LOGGER.setLevel(logging.ERROR)

    config = load_composite_controller_config(controller="BASIC", robot=robot)
    if level == "torque":
        # robosuite's JOINT_TORQUE controller, with its goal replaced each physics step by
        # arbor's OSC (drive_with_arbor) and no gravity compensation of its own: arbor's model
        # supplies it.
        config["body_parts"]["right"] = {
            "type": "JOINT_TORQUE",
            "input_max": 1,
            "input_min": -1,
            "output_max": 1,
            "output_min": -1,
            "interpolation": None,
            "use_torque_compensation": False,
            "gripper": {"type": "GRIP"},
        }
    env = suite.make(
        "Stack",
        robots=robot,
        controller_configs=config,
        has_renderer=False,
        has_offscreen_renderer=False,
        use_camera_obs=False,
        use_object_obs=True,
        control_freq=20,
        horizon=1000,
        reward_shaping=False,
        hard_reset=False,
        seed=seed,
    )
    sampler = env.placement_initializer
    sampler.x_range = [-range_m, range_m]
    sampler.y_range = [-range_m, range_m]
    return env


def drive_with_arbor(env, ctl: Controller, spent: Optional[List[float]] = None) -> None:
    """Torque level: each physics step robosuite's arm controller asks arbor's OSC for the
    joint torques of the joint state it has just read (the gripper stays robosuite's). The
    seconds arbor takes are added to ``spent[0]``."""
    robot = env.robots[0]
    part = robot.part_controllers["right"]
    data = env.sim.data
    dt = env.model_timestep
    lo, hi = part.torque_limits
    grip_q = robot._ref_gripper_joint_pos_indexes["right"]
    grip_v = robot._ref_gripper_joint_vel_indexes["right"]

    def run_controller():
        part.update()
        state = {
            "robot0_joint_pos": data.qpos[robot._ref_joint_pos_indexes],
            "robot0_joint_vel": data.qvel[robot._ref_joint_vel_indexes],
            "robot0_gripper_qpos": data.qpos[grip_q],
            "robot0_gripper_qvel": data.qvel[grip_v],
        }
        t0 = time.perf_counter()
        part.torques = np.clip(ctl.torques(state, dt), lo, hi)
        if spent is not None:
            spent[0] += time.perf_counter() - t0
        return part.torques

    part.run_controller = run_controller


def free_sawyer_base(env) -> None:
    """Takes robosuite 1.5.2's Sawyer arm-base collision box out of collisions: it
    interpenetrates the first link's (a 300 N contact at every start), whose friction locks
    joint j0 against 24 N m. A stated condition of the runs that use it (``--free-base``)."""
    m = env.sim.model
    g = m.geom_name2id("robot0_base_col")
    m.geom_contype[g] = 0
    m.geom_conaffinity[g] = 0


def reseed(env, seed: int) -> None:
    """Draws the next reset (placement, the robot's start noise) from ``seed`` alone."""
    rng = np.random.default_rng(seed % (1 << 63))
    env.rng = rng
    env.placement_initializer.rng = rng


def run_episode(env, ctl: Controller, index: int, seed: int, cost: List[float], step_cost: List[float],
                max_steps: Optional[int] = None) -> bool:
    """One episode of ``ctl``'s tree in ``env``; True if robosuite's check held after a step.
    ``max_steps`` cuts it short of the horizon (recording only: a report's episodes run to it)."""
    reseed(env, seed)
    obs = env.reset()
    torque_s = [0.0]
    if ctl.level == "torque":
        # robosuite makes its controllers afresh at each reset.
        drive_with_arbor(env, ctl, torque_s)
    ctl.reset(obs, seed=seed, episode=index)
    success = False
    after = 0
    for _ in range(min(env.horizon, max_steps or env.horizon)):
        t0 = time.perf_counter()
        action = ctl.act(obs)
        t1 = time.perf_counter()
        torque_s[0] = 0.0
        obs, _, done, _ = env.step(np.asarray(action))
        t2 = time.perf_counter()
        # At the torque level arbor's OSC runs inside env.step: its time is arbor's.
        cost.append(t1 - t0 + torque_s[0])
        step_cost.append(t2 - t1 - torque_s[0])
        if env._check_success():
            success = True
            break
        if ctl.status() != "running":
            after += 1
            if after > AFTER_TREE:
                break
        if done:
            break
    ctl.close(success, "robosuite Stack._check_success()")
    return success


def main(argv: Optional[List[str]] = None) -> int:
    p = argparse.ArgumentParser(prog="python -m arbor.robosuite", description=__doc__.splitlines()[0])
    p.add_argument("tree")
    p.add_argument("--episodes", type=int, default=20)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--range", type=float, default=0.08, help="placement half-range, m (robosuite: 0.08, seed 001: 0.15)")
    p.add_argument("--robot", default="Sawyer", choices=["Sawyer", "Panda"])
    p.add_argument("--level", default="command", choices=["command", "torque"],
                   help="command: robosuite's OSC_POSE executes arbor's task-space command; torque: arbor's OSC drives the joints")
    p.add_argument("--scene", help="the outside scene file (default: the robot's in scenes/robosuite/)")
    p.add_argument("--world", action="append", default=[], help="KEY=VALUE override of the scene, as run-tree's --world")
    p.add_argument("--shard", help="K/N: run only the K-th (from 0) of N blocks of the episodes")
    p.add_argument("--free-base", action="store_true",
                   help="Sawyer: take its arm-base collision box out of collisions (it locks joint j0; see free_sawyer_base)")
    p.add_argument("--json", help="write the report here")
    p.add_argument("--tick-log", help="write the first episode's tick log (JSON lines) here")
    p.add_argument("--record", help="write a dataset here (a LeRobot folder, or .npz), as run-tree --record; "
                   "give each --shard its own")
    p.add_argument("--record-all", action="store_true", help="keep failed episodes in the dataset too")
    p.add_argument("--record-feature", action="append", default=[], help="also record this feature (repeatable)")
    p.add_argument("--expert", help="DAgger: label the frames with this tree's action, ticked in shadow")
    p.add_argument("--expert-mix", type=float, default=0.0,
                   help="DAgger's β: the probability each period that the expert's command drives robosuite")
    p.add_argument("--max-steps", type=int, help="end an episode after this many periods (recording only)")
    p.add_argument("--quiet", action="store_true")
    a = p.parse_args(argv)
    if not a.record and (a.expert or a.record_all or a.record_feature):
        p.error("--expert, --record-all and --record-feature need --record DIR")
    if a.max_steps and not a.record:
        p.error("--max-steps cuts episodes short of robosuite's horizon: only for --record")
    scene = a.scene or SCENES[(a.robot, a.level)]
    ctl = Controller(a.tree, scene, world=a.world, tick_log=bool(a.tick_log))
    if a.record:
        ctl.record(a.record_feature, a.expert, a.expert_mix)
    level = ctl.level
    env = make_env(a.robot, a.range, "torque" if level == "torque" else "command", a.seed)
    if a.free_base:
        free_sawyer_base(env)
    first, last = shard_bounds(a.episodes, a.shard)
    cost: List[float] = []
    step_cost: List[float] = []
    wins = 0
    for i in range(first, last):
        ok = run_episode(env, ctl, i, episode_seed(a.seed, i), cost, step_cost, a.max_steps)
        wins += ok
        if not a.quiet:
            print(f"episode {i}: {'success' if ok else 'failure'} ({wins}/{i - first + 1})", file=sys.stderr)
    report = shard_report(ctl.report(a.seed), a.episodes, a.shard)
    report["conditions"] = {
        "robosuite": _version("robosuite"),
        "mujoco": _version("mujoco"),
        "robot": a.robot,
        "placement_range_m": a.range,
        "controller": "JOINT_TORQUE (arbor's OSC)" if level == "torque" else "OSC_POSE, robosuite's default gains",
        "control_freq": 20,
        "horizon": 1000,
        "hard_reset": False,
        "free_base": bool(a.free_base),
    }
    if a.record:
        report["conditions"]["recorded"] = {"expert": a.expert, "expert_mix": a.expert_mix,
                                            "max_steps": a.max_steps}
    report["cost"] = {
        "arbor_per_period_s": float(np.mean(cost)) if cost else 0.0,
        "env_step_s": float(np.mean(step_cost)) if step_cost else 0.0,
        "ratio": float(np.sum(cost) / np.sum(step_cost)) if step_cost else 0.0,
    }
    write_outputs(ctl, report, a.json, a.tick_log, a.seed)
    if a.record:
        print(ctl.write_dataset(a.record, all=a.record_all))
    print(f"arbor per period {1e3 * report['cost']['arbor_per_period_s']:.3f} ms, robosuite env.step "
          f"{1e3 * report['cost']['env_step_s']:.2f} ms ({100 * report['cost']['ratio']:.2f} %)")
    return 0


def shard_bounds(episodes: int, shard: Optional[str]):
    """The episodes ``--shard K/N`` runs of ``episodes``: the K-th (from 0) of N blocks."""
    if not shard:
        return 0, episodes
    k, n = (int(x) for x in shard.split("/"))
    return episodes * k // n, episodes * (k + 1) // n


def shard_report(report: Dict[str, Any], episodes: int, shard: Optional[str]) -> Dict[str, Any]:
    """``report`` with the episodes requested and, for a shard, which block it is (what
    ``run-tree merge`` checks when it joins shards)."""
    first, last = shard_bounds(episodes, shard)
    report["episodes_requested"] = last - first
    if shard:
        k, n = (int(x) for x in shard.split("/"))
        report["shard"] = {"index": k, "of": n, "first": first, "end": last, "episodes_total": episodes}
    return report


def write_outputs(ctl: Controller, report: Dict[str, Any], json_path: Optional[str],
                  tick_log: Optional[str], seed: int) -> None:
    """What an adapter's run writes: the report (``--json``), the first episode's tick log
    (``--tick-log``), and run-tree's table on stdout."""
    if json_path:
        _write(json_path, json.dumps(report, indent=1))
    if tick_log:
        log = ctl.tick_log(0)
        if log:
            _write(tick_log, log)
    print(ctl.report_text(seed))


def _version(pkg: str) -> str:
    try:
        from importlib.metadata import version

        return version(pkg)
    except Exception:  # noqa: BLE001 - a version is only reported
        return "unknown"


def _write(path: str, text: str) -> None:
    """Writes ``text`` whole or not at all (a temp file renamed over ``path``)."""
    tmp = f"{path}.tmp{os.getpid()}"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)


if __name__ == "__main__":
    sys.exit(main())
