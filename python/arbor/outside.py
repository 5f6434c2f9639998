"""A tree controlling a world arbor does not simulate: robosuite, another simulator, a robot.

The scene file's ``outside:`` section says what each of the world's observations means and what
action it takes back (docs/worlds.md). Each control period the world hands its observation (a
dict of arrays, e.g. robosuite's) to :meth:`Controller.act`, which ticks the tree once and returns
the world's action; the world's own referee judges the episode (:meth:`Controller.close`).
"""
from __future__ import annotations

import json
import os
from typing import Any, Dict, Iterable, List, Mapping, Optional, Union

import numpy as np

from . import _arbor

PathLike = Union[str, "os.PathLike[str]"]


class Controller:
    """``tree`` (a tree file of arbor's arm or hockey world) against the outside world ``scene``
    describes (an arm world for an arm tree, a table for a hockey tree).

    ``world`` overrides the scene as ``run-tree --world`` does; ``tick_log`` keeps each
    episode's status changes (:meth:`tick_log`). Raises :class:`arbor.TreeError` naming the
    file, line and column of a problem in either file.
    """

    def __init__(self, tree: PathLike, scene: PathLike, world: Optional[Iterable[str]] = None,
                 tick_log: bool = False) -> None:
        from . import _reraise, world_overrides

        self._c = _reraise(_arbor.Controller, os.fspath(tree), os.fspath(scene),
                           world=world_overrides(world), tick_log=tick_log)
        self._keys = self._c.keys()
        self.level: str = self._c.level()
        self.kind: str = self._c.kind()

    def keys(self) -> List[str]:
        """The observation keys the scene maps (the only ones read)."""
        return list(self._keys)

    def _obs(self, obs: Mapping[str, Any]) -> Dict[str, List[float]]:
        return {k: np.asarray(obs[k], dtype=np.float64).ravel().tolist() for k in self._keys if k in obs}

    def reset(self, obs: Mapping[str, Any], seed: int = 0, episode: Optional[int] = None) -> None:
        """Starts episode ``episode`` (default: the next) at the world's first observation;
        ``seed`` is the world's, for the report. An episode left open is closed first and
        counts as failed."""
        self._c.reset(self._obs(obs), seed, episode)

    def act(self, obs: Mapping[str, Any]) -> np.ndarray:
        """One control period: the tree ticked once against ``obs``; the world's action."""
        return np.asarray(self._c.act(self._obs(obs)), dtype=np.float64)

    def torques(self, obs: Mapping[str, Any], dt_s: float) -> np.ndarray:
        """Torque level: the arm's joint torques (N m) for ``obs``'s joint state, one physics
        step of ``dt_s`` on."""
        return np.asarray(self._c.torques(self._obs(obs), dt_s), dtype=np.float64)

    def close(self, success: bool, detail: str = "the world's success check",
              violations: Iterable[str] = ()) -> None:
        """Ends the episode as the world's referee judged it; a running tree is halted, once.
        ``violations``: the constraint kinds the world's own functions found violated in the
        episode (a table's ``joint_position``, ``joint_velocity``, ``ee_position``)."""
        self._c.close(bool(success), detail, list(violations))

    def status(self) -> Optional[str]:
        """``running``, ``success`` or ``failure``: the tree's status (None before a reset)."""
        return self._c.status()

    def ticks(self) -> int:
        """Control periods ticked in this episode."""
        return self._c.ticks()

    def grip_and_goal(self):
        """The grip point and the OSC's position goal, world frame, m (for plots)."""
        p, g = self._c.grip_and_goal()
        return np.asarray(p), np.asarray(g)

    def table_view(self) -> Dict[str, np.ndarray]:
        """A table's view now, table frame (m, m/s, rad): ``puck_position``, ``puck_velocity``,
        ``mallet_position``, ``mallet_velocity`` (forward kinematics of the observed joints),
        ``mallet_reference`` (x, y, vx, vy last commanded), ``joint_positions``,
        ``joint_velocities``."""
        return {k: np.asarray(v) for k, v in self._c.table_view().items()}

    def report(self, seed: int = 0) -> Dict[str, Any]:
        """The closed episodes' report, as ``run-tree --json`` writes it."""
        return json.loads(self._c.report(seed)[0])

    def report_text(self, seed: int = 0) -> str:
        """The same as ``run-tree``'s table."""
        return self._c.report(seed)[1]

    def tick_log(self, k: int) -> Optional[str]:
        """Episode ``k``'s tick log as JSON lines (``tick_log=True``)."""
        return self._c.tick_log(k)

    def record(self, features: Iterable[str] = (), expert: Optional[PathLike] = None,
               expert_mix: float = 0.0) -> None:
        """Records a dataset frame each control period from the next episode on, as
        ``run-tree --record`` does in arbor's world: the scene's features, those the tree's
        learned leaves observe and ``features``; the action and the leaf that acted. With
        ``expert`` (a tree file, e.g. ``trees/stack_reactive.yaml``) each frame carries that
        tree's action instead, ticked in shadow on the same observation (DAgger's label), and
        with probability ``expert_mix`` (β) each period its command is the one returned."""
        from . import _reraise

        _reraise(self._c.record, list(features), None if expert is None else os.fspath(expert),
                 float(expert_mix))

    def write_dataset(self, path: PathLike, all: bool = False) -> str:
        """Writes the recorded episodes (the successful ones, or ``all``) as a LeRobot v3.0
        folder, or one ``.npz`` if ``path`` ends so, whole or not at all; what it wrote."""
        return self._c.write_dataset(os.fspath(path), all)
