"""Many environments of one tree, stepped side by side on Rust threads with the GIL released.

:class:`TreeVecEnv` is a :class:`gymnasium.vector.VectorEnv` (autoreset ``SAME_STEP``: an
environment whose episode ended has started its next one, and its last observation is in
``infos["final_obs"]``). :func:`sb3` wraps it as a Stable-Baselines3 ``VecEnv`` (per-environment
info dicts with ``terminal_observation``, and Monitor's ``episode`` statistics). Environment ``i``'s ``k``-th episode is episode
``k · num_envs + i`` of ``run-tree --seed seed``.
"""

from __future__ import annotations

import os
import time
from typing import Any, Dict, List, Optional

import gymnasium as gym
import numpy as np

from . import _arbor, _reraise, world_overrides
from .env import _spaces


def _as_infos(infos: List[Dict[str, Any]], n: int, width: int) -> List[Dict[str, Any]]:
    for d in infos:
        if "terminal_observation" in d:
            d["terminal_observation"] = np.frombuffer(d["terminal_observation"], dtype=np.float32).copy()
    return infos


class TreeVecEnv(gym.vector.VectorEnv):
    """``num_envs`` environments of the tree at ``path`` (see the module's doc)."""

    metadata = {"autoreset_mode": gym.vector.AutoresetMode.SAME_STEP}

    def __init__(self, path, num_envs: int, seed: int = 0, reward: str = "goal", world=None):
        self.path = os.fspath(path)
        self._vec = _reraise(
            _arbor.VecEnv, self.path, num_envs, seed=seed, reward=reward, world=world_overrides(world)
        )
        self.num_envs = num_envs
        self.spec_dict = dict(self._vec.spec())
        self.single_observation_space, self.single_action_space = _spaces(self.spec_dict)
        self.observation_space = gym.vector.utils.batch_space(self.single_observation_space, num_envs)
        self.action_space = gym.vector.utils.batch_space(self.single_action_space, num_envs)
        self._width = self.single_observation_space.shape[0]
        self._seed = seed

    def _obs(self, raw: bytes) -> np.ndarray:
        return np.frombuffer(raw, dtype=np.float32).reshape(self.num_envs, self._width).copy()

    def reset(self, *, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None):
        if isinstance(seed, (list, tuple)):
            seed = seed[0]
        obs, infos = self._vec.reset(seed)
        return self._obs(obs), self._merge(infos)

    def step_raw(self, actions):
        """Steps with per-environment info dicts (what :func:`sb3` needs)."""
        a = np.ascontiguousarray(actions, dtype=np.float32).reshape(self.num_envs, -1)
        obs, rewards, terminated, truncated, infos = self._vec.step(a.tobytes())
        return (
            self._obs(obs),
            np.asarray(rewards, dtype=np.float64),
            np.asarray(terminated, dtype=bool),
            np.asarray(truncated, dtype=bool),
            _as_infos(infos, self.num_envs, self._width),
        )

    def step(self, actions):
        obs, rewards, terminated, truncated, infos = self.step_raw(actions)
        merged = self._merge(infos)
        done = terminated | truncated
        if done.any():
            final = np.zeros((self.num_envs, self._width), dtype=np.float32)
            for i, d in enumerate(infos):
                if "terminal_observation" in d:
                    final[i] = d["terminal_observation"]
            merged["final_obs"] = final
            merged["_final_obs"] = done
        return obs, rewards, terminated, truncated, merged

    def _merge(self, infos: List[Dict[str, Any]]) -> Dict[str, Any]:
        """Gymnasium's vector info layout: each key an array over environments, with a mask."""
        out: Dict[str, Any] = {}
        keys = ["subtask", "goal", "t_s", "is_success"]
        for k in keys:
            present = np.array([k in d for d in infos])
            if not present.any():
                continue
            values = [d.get(k) for d in infos]
            out[k] = np.array(values, dtype=object if k == "subtask" else None)
            out["_" + k] = present
        out["violations"] = [d.get("violations", []) for d in infos]
        out["outcome"] = [d.get("outcome") for d in infos]
        return out

    def close_extras(self, **kwargs):
        self._vec = None


def sb3(venv: TreeVecEnv):
    """The same environments as a Stable-Baselines3 ``VecEnv`` (imports stable_baselines3)."""
    from stable_baselines3.common.vec_env.base_vec_env import VecEnv as _SB3VecEnv

    class ArborSB3VecEnv(_SB3VecEnv):
        def __init__(self, inner: TreeVecEnv):
            self.inner = inner
            super().__init__(inner.num_envs, inner.single_observation_space, inner.single_action_space)
            self._actions = None
            self._seed = None
            self._returns = np.zeros(inner.num_envs)
            self._lengths = np.zeros(inner.num_envs, dtype=int)
            self._t0 = time.time()

        def reset(self):
            obs, _ = self.inner.reset(seed=self._seed)
            self._seed = None
            self._returns[:] = 0
            self._lengths[:] = 0
            return obs

        def step_async(self, actions):
            self._actions = actions

        def step_wait(self):
            obs, rewards, terminated, truncated, infos = self.inner.step_raw(self._actions)
            self._returns += rewards
            self._lengths += 1
            for i, (d, tr, te) in enumerate(zip(infos, truncated, terminated)):
                d["TimeLimit.truncated"] = bool(tr and not te)
                if tr or te:
                    # What SB3's Monitor records, so its logger reports returns and lengths.
                    d["episode"] = {"r": float(self._returns[i]), "l": int(self._lengths[i]),
                                    "t": round(time.time() - self._t0, 6)}
                    self._returns[i], self._lengths[i] = 0.0, 0
            return obs, rewards.astype(np.float32), terminated | truncated, infos

        def seed(self, seed=None):
            self._seed = seed
            return [seed] * self.num_envs

        def close(self):
            self.inner.close()

        def get_attr(self, attr_name, indices=None):
            return [getattr(self.inner, attr_name)] * len(self._indices(indices))

        def set_attr(self, attr_name, value, indices=None):
            setattr(self.inner, attr_name, value)

        def env_method(self, method_name, *args, indices=None, **kwargs):
            return [getattr(self.inner, method_name)(*args, **kwargs)] * len(self._indices(indices))

        def env_is_wrapped(self, wrapper_class, indices=None):
            return [False] * len(self._indices(indices))

        def _indices(self, indices):
            if indices is None:
                return range(self.num_envs)
            if isinstance(indices, int):
                return [indices]
            return indices

    return ArborSB3VecEnv(venv)
