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


def _still_world():
    """A world that never moves: the Sawyer at its start pose, the hand open, two cubes apart."""
    return {
        "q": [0.0, -1.18, 0.0, 2.18, 0.0, 0.57, -1.57],
        "qd": [0.0] * 7,
        "f": [0.0115, -0.0115],
        "a_pos": [0.05, 0.05, 0.82], "a_quat": [0.0, 0.0, 0.0, 1.0],
        "b_pos": [-0.05, -0.05, 0.825], "b_quat": [0.0, 0.0, 0.0, 1.0],
    }


def test_an_episode_closed_early_is_halted_once_and_reported_once():
    # The still world reports no tool pose, so the map's tool check is taken out.
    ctl = arbor.Controller(TREE, SCENE, world=["outside.observation.tool=~"])
    obs = _still_world()
    ctl.reset(obs, seed=3)
    for _ in range(10):
        action = ctl.act(obs)
        assert len(action) == 7 and action[0] == -1.0, "the hand stays open while it primes"
    assert ctl.status() == "running" and ctl.ticks() == 10
    ctl.close(False, "stopped by the test")
    ctl.close(True, "a second close records nothing")
    report = ctl.report(seed=3)
    assert report["episodes"] == 1 and report["successes"] == 0
    prime = report["subtasks"]["tree/sequence[0]/pick/sequence[0]/prime"]
    assert prime == {"node": prime["node"], "attempts": 1, "successes": 0}, "halted once, not succeeded"
    assert report["failures"][0]["goal"].startswith("the world's own check")
    # A reset without a close closes the open episode first, as failed.
    ctl.reset(obs)
    ctl.act(obs)
    ctl.reset(obs)
    assert ctl.report()["episodes"] == 2


def test_frames_recorded_from_outside_carry_the_experts_label_in_shadow(tmp_path):
    import numpy as np

    # A learner that only waits, labelled by the reactive expert (DAgger): the world gets the
    # learner's command (nothing moves), the frames the expert's (prime toward cubeA).
    ctl = arbor.Controller("tests/fixtures/outside/wait.yaml", SCENE, world=["outside.observation.tool=~"])
    ctl.record(["cubeB_position"], expert="trees/stack_reactive.yaml")
    obs = _still_world()
    ctl.reset(obs, seed=5)
    for _ in range(6):
        action = ctl.act(obs)
        assert list(action[1:4]) == [0.0, 0.0, 0.0], "the waiting learner commands nothing"
    ctl.close(True, "kept")
    line = ctl.write_dataset(tmp_path / "frames.npz")
    assert "(1 episodes, 6 frames)" in line, line
    d = np.load(tmp_path / "frames.npz")
    assert d["action"].shape == (6, 5), "dx, dy, dz, grip, dyaw a period"
    labels = [str(d["tasks"][i]) for i in d["task_index"]]
    assert all(l.endswith("/prime") for l in labels), labels
    ee = d["observation.ee_to_cubeA"][0]
    assert np.sign(d["action"][0][0]) == np.sign(ee[0]) and np.sign(d["action"][0][1]) == np.sign(ee[1]), \
        "the expert primes toward cubeA"
    np.testing.assert_allclose(d["observation.cubeB_position"][0], [-0.05, -0.05, 0.825], atol=1e-6)
    with pytest.raises(ValueError):
        ctl.record(expert_mix=0.5)
    with pytest.raises(arbor.TreeError) as e:
        ctl.record(["cubeB_speed"])
    assert "cubeB_speed" in str(e.value) and "unknown observation feature" in str(e.value), str(e.value)
    # An object the world does not report is refused at its first observation.
    ctl.record(["ee_to_cubeZ"])
    with pytest.raises(ValueError) as e:
        ctl.reset(obs)
    assert "ee_to_cubeZ" in str(e.value) and "cubeZ" in str(e.value), str(e.value)
