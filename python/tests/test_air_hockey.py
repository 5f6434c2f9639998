"""arbor's adapter to the Air Hockey Challenge, checked against frames recorded from the
challenge's own env (tests/fixtures/outside/air_hockey_challenge.json, made by
``python -m arbor.tools.record_air_hockey_fixture`` at the challenge's commit 973b654; the
challenge itself is not in a package registry and does not run here).

Every number these tests compare arbor with is the challenge's: its MuJoCo puck joints, its own
forward kinematics, its constraint functions, and how its interpolator and PD answered the
actions arbor sent."""

import json

import numpy as np
import pytest

import arbor

SCENE = "scenes/air_hockey_challenge/3dof.yaml"
FIXTURE = "tests/fixtures/outside/air_hockey_challenge.json"
TREES = {"hit": "trees/hockey_hit.yaml", "defend": "trees/hockey_defend.yaml"}
#: The challenge's joint limits (planar_robot_1.xml; its env_info) and its constraints' 95 %.
Q_LIMIT = np.array([2.9670597, 1.8, 2.0943951])
QD_LIMIT = np.array([np.pi / 2, np.pi / 2, 2 * np.pi / 3])


def episodes():
    with open(FIXTURE) as f:
        return json.load(f)["episodes"]


def frames_seen_by_arbor(episode):
    """arbor's view after taking in each recorded observation, and its action for it."""
    ctl = arbor.Controller(TREES[episode["task"]], SCENE)
    assert ctl.kind == "hockey" and ctl.level == "joint_reference"
    frames = episode["frames"]
    ctl.reset({"obs": frames[0]["obs"]}, seed=episode["seed"])
    out = []
    for f in frames:
        a = ctl.act({"obs": np.asarray(f["obs"])})
        out.append((f, ctl.table_view(), a))
    ctl.close(False, "replayed")
    return out


@pytest.mark.parametrize("k", range(4))
def test_the_puck_is_where_the_challenges_mujoco_has_it_in_the_table_frame(k):
    for f, view, _ in frames_seen_by_arbor(episodes()[k]):
        assert np.allclose(view["puck_position"], f["puck_table"], atol=1e-9), (f["step"], view, f["puck_table"])
        # Velocities are the same in both frames (a translation apart).
        assert np.allclose(view["puck_velocity"], f["obs"][3:5], atol=1e-12)


@pytest.mark.parametrize("k", range(4))
def test_the_mallet_is_where_the_challenges_own_kinematics_put_it(k):
    # Joint order and the base: arbor's URDF forward kinematics of the observed joints against
    # the challenge's MuJoCo forward kinematics and robot_to_world.
    worst = 0.0
    for f, view, _ in frames_seen_by_arbor(episodes()[k]):
        worst = max(worst, float(np.linalg.norm(view["mallet_position"] - np.asarray(f["ee_table"][:2]))))
        assert np.allclose(view["joint_positions"], f["obs"][6:9], atol=0)
    assert worst < 1e-4, f"{worst * 1e3:.3f} mm from the challenge's forward kinematics"


@pytest.mark.parametrize("k", range(4))
def test_the_challenges_table_constraint_reads_the_mallet_as_arbor_does(k):
    # ee_constr[0] is x_lb - x with x_lb 0.58415 in the robot frame (the home end's rim less the
    # mallet's radius), [1] y_lb - y and [2] y - y_ub with |y_b| 0.47085, all of the joints the
    # env observed after the step.
    e = episodes()[k]
    ctl = arbor.Controller(TREES[e["task"]], SCENE)
    for f in e["frames"]:
        obs = list(f["obs"])
        obs[6:9] = f["next_q"]
        ctl.reset({"obs": obs})
        x, y = ctl.table_view()["mallet_position"]
        c = f["constraints"]["ee_constr"]
        assert abs(c[0] - (0.58415 - (x + 1.51))) < 1e-4, (f["step"], c, x)
        assert abs(c[1] - (-0.47085 - y)) < 1e-4 and abs(c[2] - (y - 0.47085)) < 1e-4, (f["step"], c, y)


def test_the_challenge_tracks_the_action_as_the_joints_at_the_periods_end():
    # The action's shape and timing: row 0 is where the challenge's cubic and PD take the joints
    # by the end of the coming 20 ms, row 1 their velocity there. The arm moved up to tens of
    # mrad a period while the challenge's answer stayed within 5 mrad of the row: an action a
    # period early or late, or its rows swapped, would be off by the period's motion.
    moved = 0
    for e in episodes():
        for f in e["frames"]:
            a = np.asarray(f["action"])
            assert a.shape == (2, 3)
            q, next_q = np.asarray(f["obs"][6:9]), np.asarray(f["next_q"])
            assert np.abs(next_q - a[0]).max() < 5e-3, (e["task"], f["step"], a, next_q)
            moved += np.abs(a[0] - q).max() > 0.01
    assert moved >= 10, "the recorded arm must move for the timing to show"


def test_arbors_actions_keep_the_challenges_joint_constraints():
    for e in episodes():
        for f, _, a in frames_seen_by_arbor(e):
            assert a.shape == (6,) and np.all(np.isfinite(a))
            assert np.all(np.abs(a[:3]) < 0.95 * Q_LIMIT), a
            assert np.all(np.abs(a[3:]) < 0.95 * QD_LIMIT), a
        # And the challenge found none violated while it ran them.
        assert all(max(v) <= 0 for f in e["frames"] for v in f["constraints"].values())


def test_the_challenges_constraint_names_are_refused_for_arbors():
    e = episodes()[0]
    ctl = arbor.Controller(TREES["hit"], SCENE)
    ctl.reset({"obs": e["frames"][0]["obs"]})
    with pytest.raises(ValueError, match="ee_position"):
        ctl.close(False, "x", ["ee_constr"])
    ctl.close(False, "x", ["ee_position", "joint_velocity"])
    r = ctl.report()
    assert r["violations"] == {"ee_position": 1, "joint_position": 0, "joint_velocity": 1}, r["violations"]
    assert r["world"]["outside"].startswith("Air Hockey Challenge")


def test_the_scenes_puck_model_is_the_challenges_decay():
    # The leaves predict the puck with the scene's model; between recorded frames where the
    # puck slides free its velocity must decay at the scene's rate (the challenge's 0.005 N s/m
    # slide damping on a 0.01 kg puck: 0.5 /s), not arbor's own table's 0.21 /s.
    import re

    text = open(SCENE).read()
    kx, ky = (float(v) for v in re.search(r"^puck_damping: \[([^,]+), ([^,]+),", text, re.M).groups())
    rates = []
    for e in episodes():
        f = e["frames"]
        for a, b in zip(f, f[1:]):
            va, vb = np.asarray(a["obs"][3:5]), np.asarray(b["obs"][3:5])
            dt = 0.02 * (b["step"] - a["step"])
            # Free flight: fast enough to measure, each component's sign kept and its speed
            # changed by under 10 % (a rim or the mallet flips or halves it).
            if (np.all(np.abs(va) > 0.3) and np.all(np.sign(va) == np.sign(vb))
                    and np.all(np.abs(vb - va) < 0.1 * np.abs(va))):
                rates.append(np.log(np.abs(va) / np.abs(vb)) / dt)
    assert len(rates) >= 5, "the fixture must hold free-sliding pucks"
    measured = np.median(np.array(rates), axis=0)
    assert abs(measured[0] - kx) < 0.02 and abs(measured[1] - ky) < 0.02, (measured, kx, ky)
