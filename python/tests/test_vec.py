"""VecEnv: environments side by side, auto-reset, as Gymnasium's and SB3's vector APIs ask."""

import numpy as np
import pytest

import arbor
from arbor.vector import TreeVecEnv

PLACE = "trees/place_agent.yaml"


def test_each_environment_runs_the_episodes_its_index_names():
    """Environment i's k-th episode is episode k·n + i of the run: the single environment given
    the same actions sees the same observations."""
    n = 2
    venv = arbor.VecEnv(PLACE, num_envs=n, seed=9)
    assert isinstance(venv, TreeVecEnv)
    rng = np.random.default_rng(1)
    obs, _ = venv.reset()
    assert obs.shape == (n, 5) and obs.dtype == np.float32
    acts = rng.uniform(-1, 1, size=(30, n, 4)).astype(np.float32)
    seen = [obs]
    for a in acts:
        obs, rew, term, trunc, info = venv.step(a)
        assert rew.shape == (n,) and term.shape == (n,)
        seen.append(obs)
    single = arbor.make_env(PLACE)
    for i in range(n):
        o, _ = single.reset(seed=9, options={"episode": i})
        assert np.array_equal(o, seen[0][i])
        for t, a in enumerate(acts):
            o, *_ = single.step(a[i])
            assert np.array_equal(o, seen[t + 1][i]), (i, t)


def test_an_ended_episode_resets_itself_keeping_its_last_observation():
    venv = arbor.VecEnv(PLACE, num_envs=2, seed=0)
    venv.reset()
    hold = np.tile(np.array([0, 0, 0, 1], dtype=np.float32), (2, 1))
    for step in range(1, 201):
        obs, rew, term, trunc, info = venv.step(hold)
        if trunc.any():
            break
    assert step == 200 and trunc.all(), "both reach the 200-period horizon together"
    assert info["_final_obs"].all()
    # The new episodes start with the cube in hand again, not where the old ones ended.
    assert not np.array_equal(info["final_obs"], obs)
    raw = venv.step_raw(hold)
    assert not raw[3].any()


def test_the_gymnasium_vector_api():
    venv = arbor.VecEnv(PLACE, num_envs=3, seed=0)
    assert venv.single_action_space.shape == (4,)
    assert venv.action_space.shape == (3, 4)
    obs, info = venv.reset(seed=4)
    assert venv.observation_space.contains(obs)
    a = venv.action_space.sample()
    obs, *_ = venv.step(a)
    assert obs.shape == (3, 5)
    with pytest.raises(ValueError, match="float32"):
        venv._vec.step(b"\0" * 12)
    venv.close()


def test_sb3_wrapper_when_stable_baselines3_is_there():
    sb3 = pytest.importorskip("stable_baselines3")
    from stable_baselines3.common.vec_env import VecEnv as SB3VecEnv

    from arbor.vector import sb3 as wrap

    v = wrap(arbor.VecEnv(PLACE, num_envs=2, seed=0))
    assert isinstance(v, SB3VecEnv)
    obs = v.reset()
    obs, rew, done, infos = v.step(np.zeros((2, 4), dtype=np.float32))
    assert obs.shape == (2, 5) and len(infos) == 2
    for _ in range(199):
        obs, rew, done, infos = v.step(np.zeros((2, 4), dtype=np.float32))
    assert done.all(), "the 200-period horizon"
    assert infos[0]["TimeLimit.truncated"] and infos[0]["episode"]["l"] == 200
    assert "terminal_observation" in infos[1]
