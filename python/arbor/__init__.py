"""arbor: behaviour trees for robots, from Python.

A task is a tree file (YAML) and the scene it names. From Python you can check a tree
(:func:`validate`), look at it (:func:`load`), run it as ``run-tree`` does (:func:`run`, the same
report as ``run-tree --json``), and train a leaf inside it: :func:`make_env` turns a tree with an
``agent`` leaf into a :class:`gymnasium.Env` whose steps are that leaf's ticks, while the rest of
the tree (a scripted pick, say) runs as it would in ``run-tree``. :class:`VecEnv` steps many such
environments on Rust threads with the GIL released.

Errors in files raise :class:`TreeError`, whose message names the file, line and column.
"""

from __future__ import annotations

import json
import os
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Union

from . import _arbor
from ._arbor import EpisodeError, Policy, Tree

__all__ = [
    "TreeError",
    "EpisodeError",
    "Tree",
    "Policy",
    "validate",
    "load",
    "run",
    "merge",
    "make_env",
    "VecEnv",
    "world_overrides",
    "Controller",
]

PathLike = Union[str, "os.PathLike[str]"]


class TreeError(_arbor.TreeError):
    """Raised when a tree or scene file does not load.

    ``str(e)`` is every error, one a line, each starting ``file:line:column``; ``e.errors`` is
    the same as a list of dicts with ``file``, ``line``, ``column``, ``node_path`` and
    ``message``.
    """


def _errors(e: BaseException) -> List[Dict[str, Any]]:
    raw = getattr(e, "errors_json", None)
    return json.loads(raw) if raw else []


def _reraise(call, *args, **kwargs):
    """Calls the extension, raising its TreeError as :class:`TreeError` with ``errors`` filled in."""
    try:
        return call(*args, **kwargs)
    except _arbor.TreeError as e:
        err = TreeError(str(e))
        err.errors = _errors(e)
        raise err from None


def _located(fn):
    """:func:`_reraise` around a whole function."""

    def wrapper(*args, **kwargs):
        return _reraise(fn, *args, **kwargs)

    wrapper.__name__ = fn.__name__
    wrapper.__doc__ = fn.__doc__
    wrapper.__qualname__ = fn.__qualname__
    return wrapper


def world_overrides(world: Union[None, Mapping[str, Any], Iterable[str]]) -> List[str]:
    """``--world`` overrides from a dict (nested or dotted keys) or a list of ``KEY=VALUE``.

    ``{"placement": {"range_m": 0.15}}`` and ``{"placement.range_m": 0.15}`` both give
    ``["placement.range_m=0.15"]``. Values are written as YAML (JSON is YAML); ``None`` removes
    the key, as ``key=~`` does.
    """
    if world is None:
        return []
    if isinstance(world, Mapping):
        out: List[str] = []

        def walk(prefix: str, v: Any) -> None:
            if isinstance(v, Mapping) and v:
                for k, x in v.items():
                    walk(f"{prefix}.{k}" if prefix else str(k), x)
            else:
                out.append(f"{prefix}=" + ("~" if v is None else json.dumps(v)))

        for k, v in world.items():
            walk(str(k), v)
        return out
    if isinstance(world, str):
        raise TypeError("world: give a dict or a list of 'KEY=VALUE' strings, not one string")
    return [str(s) for s in world]


@_located
def validate(path: PathLike) -> int:
    """Checks a tree (or scene) file and every leaf in it; the number of nodes (0 for a scene).

    Raises :class:`TreeError` naming the file, line and column of each problem.
    """
    return _arbor.validate(os.fspath(path))


@_located
def load(path: PathLike) -> Tree:
    """Loads and checks a tree file: ``show()`` lists it, ``nodes()`` gives each node."""
    return _arbor.load(os.fspath(path))


@_located
def run(
    path: PathLike,
    episodes: int = 1,
    seed: int = 0,
    world: Union[None, Mapping[str, Any], Iterable[str]] = None,
    threads: Optional[int] = None,
    shard: Optional[Tuple[int, int]] = None,
    episode: Optional[int] = None,
    name: Optional[str] = None,
) -> Dict[str, Any]:
    """Runs a tree as ``run-tree`` does and returns its ``--json`` report as a dict.

    ``episodes`` seeded episodes of run ``seed`` on ``threads`` threads (default: every core);
    ``world`` overrides the scene (see :func:`world_overrides`); ``shard=(k, n)`` runs only the
    k-th (from 0) of n contiguous blocks of the episodes, for :func:`merge`; ``episode=i`` only
    episode i. ``name`` is how the report names the tree (default: ``path``).
    """
    text = _arbor.run(
        os.fspath(path),
        episodes=episodes,
        seed=seed,
        world=world_overrides(world),
        threads=threads,
        shard=shard,
        episode=episode,
        name=name,
    )
    return json.loads(text)


def merge(reports: Sequence[Mapping[str, Any]]) -> Dict[str, Any]:
    """Joins the reports of every shard of one run into the whole run's report."""
    return json.loads(_arbor.merge([json.dumps(r) for r in reports]))


def make_env(
    path: PathLike,
    reward: str = "goal",
    world: Union[None, Mapping[str, Any], Iterable[str]] = None,
    seed: Optional[int] = None,
):
    """A :class:`gymnasium.Env` of a tree with an ``agent`` leaf; see :class:`arbor.env.TreeEnv`.

    ``reward`` is ``"goal"`` (1 when the goal holds), ``"stack"`` (seed 001's shaped stacking
    reward, cubeA onto cubeB; ``"stack:A:B"`` for other bricks) or ``"hit"`` (seed 002's hit
    reward with its −9000 constraint penalty).
    """
    from .env import TreeEnv

    return TreeEnv(path, reward=reward, world=world, seed=seed)


def VecEnv(path: PathLike, num_envs: int, seed: int = 0, reward: str = "goal", world=None):
    """Environments of one tree stepped side by side on Rust threads; see :mod:`arbor.vector`."""
    from .vector import TreeVecEnv

    return TreeVecEnv(path, num_envs=num_envs, seed=seed, reward=reward, world=world)


from .outside import Controller  # noqa: E402 - it imports _reraise and world_overrides from here
