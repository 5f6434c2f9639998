"""Type stubs of the extension module (the Rust side of arbor)."""

from typing import Any, Dict, List, Optional, Sequence, Tuple

class TreeError(Exception):
    """A tree or scene file did not load; the message names file, line and column."""

    errors_json: str

class EpisodeError(RuntimeError):
    """An episode could not run: its scene did not build, or something inside it panicked."""

def validate(path: str) -> int: ...
def run(
    path: str,
    episodes: int = 1,
    seed: int = 0,
    world: Sequence[str] = ...,
    threads: Optional[int] = None,
    shard: Optional[Tuple[int, int]] = None,
    episode: Optional[int] = None,
    name: Optional[str] = None,
) -> str: ...
def merge(reports: Sequence[str]) -> str: ...
def load(path: str) -> Tree: ...

class Tree:
    """A loaded, checked tree."""

    task: Optional[str]
    file: str
    def show(self) -> str:
        """The tree, subtrees expanded, one node a line with its ports."""
    def nodes(self) -> List[Dict[str, Any]]:
        """Every node in pre-order: path, kind, label, class, file, line, column, ports, children."""
    def __len__(self) -> int: ...

class Env:
    def __init__(self, path: str, reward: str = "goal", world: Sequence[str] = ...) -> None: ...
    def spec(self) -> Dict[str, Any]: ...
    def reset(self, seed: int, index: int) -> Tuple[bytes, Dict[str, Any]]: ...
    def step(self, action: Sequence[float]) -> Tuple[bytes, float, bool, bool, Dict[str, Any]]: ...

class VecEnv:
    num_envs: int
    def __init__(
        self, path: str, num_envs: int, seed: int = 0, reward: str = "goal", world: Sequence[str] = ...
    ) -> None: ...
    def spec(self) -> Dict[str, Any]: ...
    def reset(self, seed: Optional[int] = None) -> Tuple[bytes, List[Dict[str, Any]]]: ...
    def step(
        self, actions: bytes
    ) -> Tuple[bytes, List[float], List[bool], List[bool], List[Dict[str, Any]]]: ...

class Policy:
    """An ONNX policy run by tract, as a `policy` leaf runs it."""

    def __init__(self, path: str, inputs: int, outputs: int) -> None: ...
    def act(self, obs: Sequence[float]) -> List[float]: ...
