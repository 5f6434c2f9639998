from os import PathLike
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Union

import gymnasium

from ._arbor import EpisodeError as EpisodeError
from ._arbor import Policy as Policy
from ._arbor import Tree as Tree

_Path = Union[str, PathLike[str]]
_World = Union[None, Mapping[str, Any], Iterable[str]]

class TreeError(Exception):
    errors: List[Dict[str, Any]]

def world_overrides(world: _World) -> List[str]: ...
def validate(path: _Path) -> int: ...
def load(path: _Path) -> Tree: ...
def run(
    path: _Path,
    episodes: int = 1,
    seed: int = 0,
    world: _World = None,
    threads: Optional[int] = None,
    shard: Optional[Tuple[int, int]] = None,
    episode: Optional[int] = None,
    name: Optional[str] = None,
) -> Dict[str, Any]: ...
def merge(reports: Sequence[Mapping[str, Any]]) -> Dict[str, Any]: ...
def make_env(path: _Path, reward: str = "goal", world: _World = None, seed: Optional[int] = None) -> gymnasium.Env: ...
def VecEnv(path: _Path, num_envs: int, seed: int = 0, reward: str = "goal", world: _World = None) -> gymnasium.vector.VectorEnv: ...
