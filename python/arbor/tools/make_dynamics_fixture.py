"""Golden kinematics and dynamics of a robot's URDF from Pinocchio, an independent
implementation, for tests/robot_dynamics.rs.

Not part of CI. Run: pip install pin numpy && python3 -m arbor.tools.make_dynamics_fixture [ROBOT] [--out FILE]
ROBOT is sawyer (the default), panda, ur5e, iiwa or iiwa14_hockey (its point the mallet frame, its base\nthe Air Hockey Challenge's (-1.51, 0, -0.1)). Writes tests/fixtures/ROBOT_pinocchio.json from
robots/ROBOT.urdf: for 12 seeded random configurations (q within the joint limits, random
velocities and accelerations), the grip point's world pose and 6 x n Jacobian (LOCAL_WORLD_ALIGNED:
linear rows then angular, world axes, about the grip point), the mass matrix (CRBA), gravity
torques, and RNEA torques. The base is placed where the stacking scene puts it: robosuite's Stack
puts each of these robots' bases at (-0.56, 0, 0.912) (base_xpos_offset["table"] of a 0.8 m table,
on the Rethink mount), the table top at z = 0.8 with its centre at the origin. A <mimic> tag (the
Robotiq's second finger) is read as the plain joint it is to arbor, which ignores mimic.
"""
import argparse
import json
import os

import numpy as np
import pinocchio as pin


def repo_root():
    """The arbor checkout: ``ARBOR_ROOT``, else the first folder holding ``Cargo.toml`` and
    ``robots/`` above this file or above the working directory. (Written here, not imported
    from the package, so this tool runs by its path without arbor installed.)"""
    if os.environ.get("ARBOR_ROOT"):
        return os.path.abspath(os.environ["ARBOR_ROOT"])
    for start in (os.path.dirname(os.path.abspath(__file__)), os.getcwd()):
        d = start
        while not (os.path.isfile(os.path.join(d, "Cargo.toml")) and os.path.isdir(os.path.join(d, "robots"))):
            if os.path.dirname(d) == d:
                break
            d = os.path.dirname(d)
        else:
            return d
    return os.getcwd()


BASES = {name: [-0.56, 0.0, 0.912] for name in ("sawyer", "panda", "ur5e", "iiwa")}
# The air-hockey iiwa14 stands where the Air Hockey Challenge puts robot 1 (table frame); its
# point is the mallet frame (the universal joint's centre, the challenge's end effector).
BASES["iiwa14_hockey"] = [-1.51, 0.0, -0.1]
FRAMES = {"iiwa14_hockey": "mallet"}


def main(argv=None):
    ap = argparse.ArgumentParser(description="Pinocchio golden dynamics for tests/robot_dynamics.rs")
    ap.add_argument("robot", nargs="?", default="sawyer", choices=sorted(BASES))
    ap.add_argument("--out", help="default tests/fixtures/ROBOT_pinocchio.json")
    args = ap.parse_args(argv)
    root = repo_root()
    URDF = os.path.join(root, "robots", f"{args.robot}.urdf")
    OUT = args.out or os.path.join(root, "tests", "fixtures", f"{args.robot}_pinocchio.json")
    BASE = BASES[args.robot]
    # urdfdom has no capsule; collisions do not enter the dynamics, so read them as cylinders.
    with open(URDF) as f:
        xml = f.read().replace("<capsule ", "<cylinder ")
    model = pin.buildModelFromXML(xml)
    if model.nq != model.nv or model.nv != model.njoints - 1:
        raise SystemExit(f"{URDF}: Pinocchio reads {model.nq} positions for {model.njoints - 1} joints "
                         "(a continuous joint, or a mimic read as one); the fixture wants one number a joint")
    masses = sum(i.mass for i in model.inertias)
    print("total moving mass", masses)
    # Place the fixed base in the world: the universe-to-first-joint placement carries it.
    for j in range(1, model.njoints):
        if model.parents[j] == 0:
            model.jointPlacements[j] = pin.SE3(np.eye(3), np.array(BASE)) * model.jointPlacements[j]
    data = model.createData()
    frame = model.getFrameId(FRAMES.get(args.robot, "grip_point"))
    rng = np.random.default_rng(20261214)
    cases = []
    for _ in range(12):
        lo, hi = model.lowerPositionLimit, model.upperPositionLimit
        q = rng.uniform(lo, hi)
        v = rng.uniform(-1.0, 1.0, model.nv)
        a = rng.uniform(-2.0, 2.0, model.nv)
        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacements(model, data)
        pose = data.oMf[frame]
        jac = pin.computeFrameJacobian(model, data, q, frame, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        mass = pin.crba(model, data, q)
        mass = np.triu(mass) + np.triu(mass, 1).T
        grav = pin.computeGeneralizedGravity(model, data, q)
        tau = pin.rnea(model, data, q, v, a)
        cases.append({
            "q": q.tolist(), "v": v.tolist(), "a": a.tolist(),
            "grip_translation": pose.translation.tolist(),
            "grip_rotation": pose.rotation.tolist(),
            "jacobian": jac.tolist(), "mass_matrix": mass.tolist(),
            "gravity": grav.tolist(), "rnea": tau.tolist(),
        })
    doc = {
        "generator": f"arbor.tools.make_dynamics_fixture, pinocchio {pin.__version__}",
        "urdf": f"robots/{args.robot}.urdf", "base_translation": BASE,
        "frame": FRAMES.get(args.robot, "grip_point"), "gravity": [0, 0, -9.81],
        "joints": [model.names[j] for j in range(1, model.njoints)],
        "cases": cases,
    }
    os.makedirs(os.path.dirname(os.path.abspath(OUT)), exist_ok=True)
    with open(OUT + ".tmp", "w") as f:
        json.dump(doc, f, indent=1)
    os.replace(OUT + ".tmp", OUT)
    print("wrote", os.path.normpath(OUT), len(cases), "cases, joints", doc["joints"])


if __name__ == "__main__":
    main()
