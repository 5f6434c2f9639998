"""Measures how the Air Hockey Challenge's own env moves its puck: the numbers of
scenes/air_hockey_challenge/3dof.yaml's puck model.

    python -m arbor.tools.measure_air_hockey_puck

Needs the challenge (docs/worlds.md). Each experiment puts the puck in the env's MuJoCo state
by hand, holds the arm at its start (the action: the start joints at rest) and reads the
observations at the env's 50 Hz:

- the velocity's decay per second along x and along y while the puck slides free (the median of
  log(v(t) / v(t + 40 ms)) / 40 ms over pucks served by the defend sampler);
- the side rims' restitution: the normal speed after a bounce over the one before, at 1-3 m/s;
- the mallet's restitution: a puck shot straight at the mallet standing still, 0.5-3 m/s.

A sample straddling a contact is skipped: the speeds compared are the last before and the
first after, each carried to the contact at the measured decay.
"""
from __future__ import annotations

from typing import List

import numpy as np

from ..air_hockey import make_env, start

PERIOD_S = 0.02


def hold(env, obs):
    return np.vstack([obs[6:9], np.zeros(3)])


def place(env, x, y, vx, vy):
    import mujoco

    d = env.base_env._data
    d.joint("puck_x").qpos[0], d.joint("puck_y").qpos[0] = x, y
    d.joint("puck_x").qvel[0], d.joint("puck_y").qvel[0] = vx, vy
    d.joint("puck_yaw").qvel[0] = 0.0
    mujoco.mj_forward(env.base_env._model, d)


def velocities(env, action, steps: int) -> np.ndarray:
    out = []
    for _ in range(steps):
        obs, _, absorbing, _ = env.step(action)
        out.append(obs[3:5].copy())
        if absorbing:
            break
    return np.array(out)


def decay(env) -> np.ndarray:
    rates: List[np.ndarray] = []
    for s in range(40):
        obs = start(env, 1000 + s)
        v = velocities(env, hold(env, obs), 300)
        for i in range(1, len(v) - 1):
            smooth = np.linalg.norm(v[i + 1] - v[i]) < 0.05 and np.linalg.norm(v[i] - v[i - 1]) < 0.05
            if smooth and np.all(np.abs(v[i]) > 0.2):
                rates.append(np.log(np.abs(v[i - 1]) / np.abs(v[i + 1])) / (2 * PERIOD_S))
    return np.median(np.array(rates), axis=0)


def restitution(env, k: float, setups) -> List[float]:
    """The normal speed's ratio across one contact, for each (x, y, vx, vy, axis, sign)."""
    out = []
    for x, y, vx, vy, axis, sign in setups:
        obs = start(env, 5)
        place(env, x, y, vx, vy)
        v = velocities(env, hold(env, obs), 60)
        i = int(np.argmax(v[:, axis] * sign < 0))
        before = abs(v[i - 2, axis]) * np.exp(-k * 2 * PERIOD_S)
        after = abs(v[i + 1, axis]) * np.exp(k * PERIOD_S)
        out.append(after / before)
    return out


def main() -> int:
    env = make_env("defend")
    k = decay(env)
    print(f"velocity decay: x {k[0]:.4f} /s, y {k[1]:.4f} /s")
    rim = restitution(env, k[1], [(-0.3, 0.25, vx, vy, 1, 1) for vy in (1.0, 2.0, 3.0) for vx in (0.0, 1.0)])
    print(f"side rim restitution: median {np.median(rim):.3f} ({', '.join(f'{r:.3f}' for r in rim)})")
    mallet = restitution(env, k[0], [(-0.45, 0.0, -v, 0.0, 0, -1) for v in (0.5, 1.0, 1.5, 2.0, 2.5, 3.0)])
    print(f"mallet restitution (at rest): median {np.median(mallet):.3f} ({', '.join(f'{r:.3f}' for r in mallet)})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
