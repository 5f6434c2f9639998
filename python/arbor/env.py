"""A tree with an ``agent`` leaf (or a ``choose`` node) as a Gymnasium environment.

The tree runs as ``run-tree`` runs it. When it ticks an ``agent`` leaf, :meth:`TreeEnv.step`
returns with that leaf's observation; the action given to the next ``step`` is what the leaf
commands, and the tree ticks on (control periods of the scene, scripted leaves and all) until an
agent leaf is ticked again or the episode ends. So an algorithm trains one leaf while the tree
does the rest. A tree whose ``choose`` nodes the agent fills instead has a ``Discrete`` action
space: the action is the index of the child to run, asked when the node asks its chooser
(``rechoose: tick`` every tick, ``end`` when the chosen child has finished).

* ``terminated``: the tree finished (Success or Failure), the goal held at the agent's turn, or
  the physics faulted; ``truncated``: the scene's horizon.
* ``info``: ``subtask`` (the agent leaf's path), ``goal`` (the goal holds now), ``violations``
  (constraint kinds so far), ``t_s``; at the end ``outcome`` (ending, success, status, failed,
  ticks, sim_s) and ``is_success``.
* ``reset(seed=s)`` is episode 0 of ``run-tree --seed s``; later ``reset()`` calls are its
  episodes 1, 2, …; ``options={"episode": i}`` picks episode i. The same actions give the same
  episode, bit for bit. An episode that ends before the tree ticks the agent (a scripted pick
  that failed) is passed over for the next; ``info["skipped"]`` lists those.
"""

from __future__ import annotations

import os
from typing import Any, Dict, Optional, Tuple

import gymnasium as gym
import numpy as np

from . import _arbor, _reraise, world_overrides


_MAX_SKIPPED = 100


def arbor_error(message):
    return _arbor.EpisodeError(message)


def _spaces(spec: Dict[str, Any]) -> Tuple[gym.spaces.Box, gym.spaces.Space]:
    n = len(spec["observation"])
    obs = gym.spaces.Box(-np.inf, np.inf, shape=(n,), dtype=np.float32)
    if spec.get("choices") is not None:
        # The agent fills ``choose`` nodes: its action is the index of the child to run.
        return obs, gym.spaces.Discrete(int(spec["choices"]))
    act = gym.spaces.Box(
        np.asarray(spec["action_low"], dtype=np.float32),
        np.asarray(spec["action_high"], dtype=np.float32),
        dtype=np.float32,
    )
    return obs, act


class TreeEnv(gym.Env):
    """A tree whose ``agent`` leaf is this environment's agent (see the module's doc)."""

    metadata = {"render_modes": []}

    def __init__(self, path, reward: str = "goal", world=None, seed: Optional[int] = None):
        super().__init__()
        self.path = os.fspath(path)
        self.reward_name = reward
        self._env = _reraise(_arbor.Env, self.path, reward=reward, world=world_overrides(world))
        self.spec_dict: Dict[str, Any] = dict(self._env.spec())
        self.observation_space, self.action_space = _spaces(self.spec_dict)
        self._seed = 0 if seed is None else int(seed)
        self._next = 0

    @property
    def observation_names(self):
        """The observation's components, e.g. ``ee_to_cubeB.x``."""
        return list(self.spec_dict["observation"])

    @property
    def action_names(self):
        """The action's components, e.g. ``dx``."""
        return list(self.spec_dict["action"])

    def reset(self, *, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None):
        super().reset(seed=seed)
        if seed is not None:
            self._seed, self._next = int(seed), 0
        if options and "episode" in options:
            self._next = int(options["episode"])
        skipped = []
        for _ in range(_MAX_SKIPPED):
            obs, info = self._env.reset(self._seed, self._next)
            info["episode_index"], info["seed"] = self._next, self._seed
            self._next += 1
            if "outcome" not in info:
                break
            # Over before the tree ticked the agent (a scripted part failed): nothing to act on.
            skipped.append(info["episode_index"])
        else:
            raise arbor_error(f"{_MAX_SKIPPED} episodes in a row ended before the tree ticked an agent leaf")
        info["skipped"] = skipped
        return np.frombuffer(obs, dtype=np.float32).copy(), info

    def step(self, action):
        a = np.asarray(action, dtype=np.float32).reshape(-1)
        obs, reward, terminated, truncated, info = self._env.step(a.tolist())
        return np.frombuffer(obs, dtype=np.float32).copy(), float(reward), terminated, truncated, info

    def close(self):
        self._env = None
