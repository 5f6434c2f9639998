"""arbor.Controller: a tree against a world from outside, from Python (docs/worlds.md).

The world here is a made-up observation stream; tests/outside.rs drives arbor's own Rapier world
through the same map, and tests/robosuite.rs robosuite's Stack."""

import os

import pytest

import arbor

TREE = "trees/stack.yaml"
SCENE = "tests/fixtures/outside/stack.yaml"


def test_the_controller_reads_only_the_keys_its_scene_maps():
    ctl = arbor.Controller(TREE, SCENE)
    assert ctl.level == "task_space"
    assert ctl.keys() == sorted(["q", "qd", "f", "tool_pos", "tool_quat", "a_pos", "a_quat", "b_pos", "b_quat"])
    assert ctl.status() is None, "no episode before the first reset"


def test_a_scene_without_outside_is_refused_naming_the_file():
    with pytest.raises(arbor.TreeError) as e:
        arbor.Controller(TREE, "scenes/stack.yaml")
    assert "scenes/stack.yaml" in str(e.value) and "outside:" in str(e.value)


def test_a_misspelt_field_of_the_map_is_refused_at_its_line(tmp_path):
    bad = tmp_path / "bad.yaml"
    text = open(SCENE).read().replace("../../../scenes/stack.yaml", os.path.abspath("scenes/stack.yaml"))
    text = text.replace("quaternion: xyzw", "quaternion: xzyw")
    bad.write_text(text)
    with pytest.raises(arbor.TreeError) as e:
        arbor.Controller(TREE, bad)
    line = next(i for i, l in enumerate(text.splitlines(), 1) if "xzyw" in l)
    assert f"{bad}:{line}:" in str(e.value) and "outside.quaternion" in str(e.value), str(e.value)


def test_an_observation_without_a_mapped_key_is_refused_naming_it():
    ctl = arbor.Controller(TREE, SCENE)
    obs = {"q": [0.0] * 7, "qd": [0.0] * 7}
    with pytest.raises(ValueError) as e:
        ctl.reset(obs)
    assert "`f`" in str(e.value) and "finger" in str(e.value), str(e.value)
