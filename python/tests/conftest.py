"""Paths the tests share: the repository root (trees are named relative to it) and run-tree."""

import os
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(autouse=True)
def at_root(monkeypatch):
    monkeypatch.chdir(ROOT)


@pytest.fixture
def run_tree():
    """The run-tree binary the Rust test harness built (ARBOR_RUN_TREE), or the release one."""
    path = os.environ.get("ARBOR_RUN_TREE", str(ROOT / "target/release/run-tree"))
    if not os.path.exists(path):
        pytest.fail(f"run-tree is not built at {path}: run `cargo test --release` (or set ARBOR_RUN_TREE)")
    return path
