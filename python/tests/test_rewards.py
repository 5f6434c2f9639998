"""Seed 001's shaped stacking reward (its section 3.1.1) against the paper's formula, computed
here from the true positions the agent observes; and the sparse goal."""

import math

import numpy as np
import pytest

import arbor

PROBE = "python/tests/reward_probe.yaml"
TABLE_TOP = 0.8  # scenes/stack.yaml
HALF_A = 0.02


def shaped(x, c):
    return 1 - math.tanh(c * x)


@pytest.mark.parametrize("reward,c1", [("stack", 1.2), ("stack:cubeA:cubeB:10", 10.0)])
def test_the_stack_reward_is_the_papers_max_of_reach_lift_and_dist(reward, c1):
    """Seed 001's c1 = 1.2 by default; a fourth field sets another (robosuite's Stack: 10)."""
    env = arbor.make_env(PROBE, reward=reward)
    rng = np.random.default_rng(3)
    obs, _ = env.reset(seed=0)
    lifted_steps = low_steps = 0
    for t in range(120):
        # Wander and sometimes open the hand, so the cube is carried, dropped and lies still.
        a = rng.uniform(-1, 1, 4).astype(np.float32)
        a[3] = 1.0 if t < 60 else -1.0
        obs, r, term, trunc, _ = env.step(a)
        if term or trunc:
            break
        a_pos, b_pos, grip = obs[0:3], obs[3:6], obs[6:9]
        x = float(np.linalg.norm(grip - a_pos))
        d1, d2 = x, float(np.linalg.norm(grip - b_pos))
        r_dist = 0.01 * shaped(d1, 10) + 0.005 * shaped(d2, 10)
        if a_pos[2] - HALF_A > TABLE_TOP + 0.04 + 1e-4:
            d = float(np.linalg.norm(a_pos[:2] - b_pos[:2]))
            assert abs(r - (1 + 0.5 * shaped(d, 1.0))) < 1e-6, (t, r)
            lifted_steps += 1
        elif a_pos[2] - HALF_A < TABLE_TOP + 0.04 - 1e-4 and float(np.linalg.norm(a_pos[:2] - b_pos[:2])) > 0.06:
            # On the table away from cubeB: reaching (with the grasp bonus or without) or dist.
            reach = 0.25 * shaped(x, c1)
            assert min(abs(r - max(reach, r_dist)), abs(r - max(reach + 0.25, r_dist))) < 1e-6, (t, r)
            low_steps += 1
    assert lifted_steps > 10 and low_steps > 5, (lifted_steps, low_steps)


@pytest.mark.parametrize("bad", ["stack:cubeA:cubeB:steep", "stack:cubeA:cubeB:-1", "reach"])
def test_a_reward_that_is_not_one_is_refused_by_name(bad):
    with pytest.raises(Exception) as e:
        arbor.make_env(PROBE, reward=bad)
    assert f"`{bad}`" in str(e.value)
