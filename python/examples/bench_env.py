"""Environment steps per second through Python, side by side in one run: arbor's place tree
(`trees/place_agent.yaml`: the agent acts every control period, so a step is one control period
of the OSC, gripper and 25 physics steps) with one environment and with `arbor.VecEnv` on both
cores, against robosuite 1.5.2's Stack (Sawyer, OSC_POSITION, 20 Hz) through its GymWrapper, one
environment and Stable-Baselines3's SubprocVecEnv with two. Random actions in the action space,
episodes reset as they end. Not part of CI.

    pip install ./python robosuite==1.5.2 mujoco==3.3.7 stable-baselines3
    python python/examples/bench_env.py [--steps 3000] [--rounds 3]

Prints one JSON line per measurement and a table; env steps per wall second (the vector rows
count every environment's step) and per CPU core used.
"""

import argparse
import json
import os
import time

import numpy as np


def arbor_single(steps):
    import arbor

    env = arbor.make_env("trees/place_agent.yaml", reward="stack")
    rng = np.random.default_rng(0)
    env.reset(seed=0)
    t0 = time.perf_counter()
    for _ in range(steps):
        _, _, term, trunc, _ = env.step(rng.uniform(-1, 1, 4).astype(np.float32))
        if term or trunc:
            env.reset()
    return steps / (time.perf_counter() - t0)


def arbor_vec(steps, n=2):
    import arbor

    venv = arbor.VecEnv("trees/place_agent.yaml", num_envs=n, seed=0, reward="stack")
    rng = np.random.default_rng(0)
    venv.reset()
    t0 = time.perf_counter()
    for _ in range(steps // n):
        venv.step(rng.uniform(-1, 1, (n, 4)).astype(np.float32))
    return (steps // n) * n / (time.perf_counter() - t0)


def robosuite_env():
    import robosuite as suite
    from robosuite.controllers import load_composite_controller_config
    from robosuite.wrappers import GymWrapper

    config = load_composite_controller_config(controller="BASIC", robot="Sawyer")
    env = suite.make("Stack", robots="Sawyer", controller_configs=config, has_renderer=False,
                     has_offscreen_renderer=False, use_camera_obs=False, control_freq=20,
                     horizon=500, reward_shaping=True)
    return GymWrapper(env)


def robosuite_single(steps):
    env = robosuite_env()
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    low, high = env.action_space.low, env.action_space.high
    t0 = time.perf_counter()
    for _ in range(steps):
        _, _, term, trunc, _ = env.step(rng.uniform(low, high))
        if term or trunc:
            env.reset()
    return steps / (time.perf_counter() - t0)


def robosuite_subproc(steps, n=2):
    from stable_baselines3.common.vec_env import SubprocVecEnv

    venv = SubprocVecEnv([robosuite_env for _ in range(n)])
    venv.reset()
    rng = np.random.default_rng(0)
    low, high = venv.action_space.low, venv.action_space.high
    t0 = time.perf_counter()
    for _ in range(steps // n):
        venv.step(rng.uniform(low, high, (n, len(low))))
    rate = (steps // n) * n / (time.perf_counter() - t0)
    venv.close()
    return rate


def arbor_control_steps(steps):
    """Control steps a second of the scripted stack on one thread (the OSC, the gripper and 25
    physics steps each, the tree's tick included): run-tree's own count over its wall time."""
    import arbor

    r = arbor.run("trees/stack.yaml", episodes=max(1, steps // 90), seed=0, threads=1)
    return r["control_steps"] / r["wall_s"]


def mujoco_control_steps(steps):
    """The 25 mj_step of robosuite's Stack scene a control period, bare (no controller)."""
    import mujoco

    env = robosuite_env().env
    env.reset()
    model, data = env.sim.model._model, env.sim.data._data
    t0 = time.perf_counter()
    for _ in range(steps):
        for _ in range(25):
            mujoco.mj_step(model, data)
    return steps / (time.perf_counter() - t0)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--steps", type=int, default=3000)
    p.add_argument("--rounds", type=int, default=3)
    a = p.parse_args()
    os.chdir(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
    rows = [
        ("arbor, 1 env", arbor_single, 1),
        ("arbor VecEnv, 2 envs", arbor_vec, 2),
        ("robosuite GymWrapper, 1 env", robosuite_single, 1),
        ("robosuite SubprocVecEnv, 2 envs", robosuite_subproc, 2),
        ("arbor control step (scripted stack, 1 thread)", arbor_control_steps, 1),
        ("MuJoCo, 25 mj_step of robosuite's Stack", mujoco_control_steps, 1),
    ]
    best = {}
    # Interleaved rounds, the best of each: this shared machine's speed drifts over minutes.
    for r in range(a.rounds):
        for name, fn, cores in rows:
            rate = fn(a.steps if "arbor" in name or "MuJoCo" in name else a.steps // 4)
            print(json.dumps({"round": r, "setup": name, "env_steps_per_s": round(rate, 1)}), flush=True)
            best[name] = max(best.get(name, 0.0), rate)
    print("\n| setup | steps / s | per core |\n| --- | --- | --- |")
    for name, _, cores in rows:
        print(f"| {name} | {best[name]:,.0f} | {best[name] / cores:,.0f} |")
    rs, ar = best["robosuite GymWrapper, 1 env"], best["arbor, 1 env"]
    print(f"\narbor ÷ robosuite, one env: {ar / rs:.1f}×; two: "
          f"{best['arbor VecEnv, 2 envs'] / best['robosuite SubprocVecEnv, 2 envs']:.1f}×")


if __name__ == "__main__":
    main()
