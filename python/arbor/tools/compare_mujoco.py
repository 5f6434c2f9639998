"""Compares a URDF from arbor.tools.mjcf_to_urdf with robosuite's own model in MuJoCo.

At the same joint positions: the grip point's pose and Jacobian, the arm's mass matrix, the
gravity torques and the moving mass, Pinocchio reading the URDF, MuJoCo robosuite's MJCF.

Not part of CI. Run: python3 -m arbor.tools.compare_mujoco ROBOT [--urdf FILE] [--configs N]
  [--seed S] [--no-finger-mass] [--no-dropped-mass] [--json FILE] [--mujoco-python PY]
  or python3 -m arbor.tools.compare_mujoco --arm ARM --gripper GRIPPER --urdf FILE [...]
(also by its path, python3 python/arbor/tools/compare_mujoco.py, without arbor installed).
ROBOT is a key of mjcf_to_urdf's ROBOTS (panda, sawyer, ur5e, iiwa), whose URDF is
robots/ROBOT.urdf unless --urdf says otherwise; ARM and GRIPPER are mjcf_to_urdf's ARMS and
GRIPPERS keys (robosuite's class names), the URDF robots/NAME.urdf with NAME as that tool names
the pair (the ROBOTS key, else ARM_GRIPPER in lower case: ur5e_panda).

Needs Pinocchio (pip install pin numpy) in the Python that runs this, and robosuite 1.5.2 with
mujoco (pip install robosuite==1.5.2 mujoco==3.3.7) either there too or in the Python that
--mujoco-python names. robosuite pulls in mink, which wants numpy < 2, and pip's Pinocchio wheels
are built for numpy 2, so they usually live in two environments: with --mujoco-python PY the
MuJoCo half runs in PY (this file by its path, which writes its numbers to a temporary JSON file;
PY needs neither arbor nor Pinocchio) and the Pinocchio half here. E.g.
  /venv-pin/bin/python python/arbor/tools/compare_mujoco.py ur5e --mujoco-python /venv-rs/bin/python

The MuJoCo side: robosuite's arm with its gripper, as ManipulatorModel.add_gripper builds it and
no mount (robosuite's RobotModel(idn=0) and gripper_factory(GRIPPER, idn="0_right"), compiled
with MjModel.from_xml_string), with every dof's armature set to 0 (robosuite gives the arms
rotor inertia; a URDF has none). The URDF side: Pinocchio's reading of the file (capsules read
as cylinders: urdfdom has no capsule, and shapes do not enter the dynamics; <mimic> read as
the plain joint it is to arbor). The arm joints are paired by name (robosuite's without its
`robot0_` prefix). Configurations: robosuite's init_qpos, then --configs (11) drawn uniformly
within the arm's joint ranges (-pi to pi for a joint without one) from numpy's
default_rng(--seed). The fingers are open: q = 0 in the URDF, and in MuJoCo where the converter
puts that (each slide finger at the open end of its range; a hinged finger's driven hinge at
its open end, the rest of its linkage at 0, the model's rest pose); the MuJoCo side runs
mjcf_to_urdf's convert (numpy only) to know those ends.

Compared, each the largest absolute difference over the configurations: the grip pose (the
URDF's grip_point frame against robosuite's grip_site, the gripper's eef body: its position in
m and its rotation matrix's entries), the 6 x n Jacobian of that point (linear rows then angular,
world axes; MuJoCo's mj_jacSite, Pinocchio's LOCAL_WORLD_ALIGNED; arm columns), the arm joints'
block of the mass matrix (mj_fullM; CRBA), the gravity torques at the arm joints (qfrc_bias at
rest; computeGeneralizedGravity), and the moving mass (bodies with a joint between them and the
world; MuJoCo's body_mass, Pinocchio's joint inertias). Both are expressed in the arm's base
frame (robosuite's root body, the URDF's `base`).

The finger bodies' inertias differ on purpose (mjcf_to_urdf replaces robosuite's placeholders by
a box's; a hinged finger's knuckles become part of a sliding finger), so the dynamics rows differ
by the fingers. --no-finger-mass makes the fingers massless on both sides (in MuJoCo every body
below a gripper joint; in the URDF every joint that is not an arm joint) and so compares the rest.
Bodies the converter's entry drops (drop_bodies: the Sawyer's head, on its first link) keep their
mass in MuJoCo unless --no-dropped-mass. What differs beyond that is the converter's other
departures (its docstring): placeholder bodies' 1e-4 kg dropped, the Rethink gripper base's
inertia from its box, a hinged finger's pads sliding instead of swinging.

Prints a table (quantity, largest absolute difference, the largest magnitude for scale), and
with --json FILE writes it with the per-configuration differences. Exits 1 when the kinematics
(grip pose, Jacobian) differ by more than --tolerance (1e-8), 0 otherwise.
"""
import argparse
import importlib.util
import json
import math
import os
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))

if __package__:
    from . import mjcf_to_urdf
else:  # run by its path: the converter is the file beside this one
    sys.path.insert(0, HERE)
    import mjcf_to_urdf

KINEMATICS = ("grip_position", "grip_rotation", "jacobian")
QUANTITIES = (  # key, what, unit
    ("grip_position", "grip point position", "m"),
    ("grip_rotation", "grip point rotation (matrix entries)", ""),
    ("jacobian", "grip point Jacobian (6 x n)", "m/rad, 1"),
    ("mass_matrix", "arm mass matrix block", "kg m^2"),
    ("gravity", "gravity torques", "N m"),
    ("moving_mass", "moving mass", "kg"),
)


def shown(path):
    """A path as printed: relative to the working directory when under it."""
    rel = os.path.relpath(path)
    return path if rel.startswith("..") else rel


def robot_names(args, ap):
    """(arm, gripper, name): ROBOT, or --arm and --gripper, named as mjcf_to_urdf names them."""
    if args.robot and (args.arm or args.gripper):
        ap.error("give ROBOT, or --arm and --gripper, not both")
    if args.robot:
        arm, gripper = mjcf_to_urdf.ROBOTS[args.robot]
        return arm, gripper, args.robot
    if args.arm and args.gripper:
        preset = next((k for k, v in mjcf_to_urdf.ROBOTS.items() if v == (args.arm, args.gripper)), None)
        return args.arm, args.gripper, preset or f"{args.arm}_{args.gripper.replace('Gripper', '')}".lower()
    ap.error("give ROBOT, or --arm and --gripper")


# ---------------------------------------------------------------------------------------------
# The MuJoCo side (robosuite, mujoco, numpy).

def mujoco_side(arm, gripper, configs, seed, finger_mass=True, dropped_mass=True):
    """robosuite's model of the arm and gripper in MuJoCo: the joint positions compared, and at
    each the grip site's pose, its Jacobian, the arm's mass matrix block and gravity torques, in
    the base's frame; JSON-ready."""
    import mujoco
    import robosuite
    from robosuite.models import robots as rs_robots
    from robosuite.models.grippers import gripper_factory

    opts = mjcf_to_urdf.options(arm, gripper)
    robosuite_dir = os.path.dirname(os.path.abspath(robosuite.__file__))
    info = mjcf_to_urdf.convert(None, robosuite_dir, opts)  # where the converter puts q = 0
    robot = getattr(rs_robots, arm)(idn=0)
    grip = gripper_factory(gripper, idn="0_right")
    robot.add_gripper(grip)
    m = mujoco.MjModel.from_xml_string(robot.get_xml())
    d = mujoco.MjData(m)
    m.dof_armature[:] = 0.0
    obj = mujoco.mjtObj

    def jid(name):
        i = mujoco.mj_name2id(m, obj.mjOBJ_JOINT, name)
        if i < 0:
            raise SystemExit(f"robosuite's {arm} with {gripper} has no joint {name}")
        return i

    arm_j = [jid(n) for n in robot.joints]
    arm_names = [n[len(robot.naming_prefix):] if n.startswith(robot.naming_prefix) else n for n in robot.joints]
    if arm_names != info["arm_joints"]:
        raise SystemExit(f"robosuite's arm joints {arm_names} are not the converter's {info['arm_joints']}")
    qadr = [int(m.jnt_qposadr[j]) for j in arm_j]
    vadr = [int(m.jnt_dofadr[j]) for j in arm_j]
    site = mujoco.mj_name2id(m, obj.mjOBJ_SITE, grip.important_sites["grip_site"])
    base = mujoco.mj_name2id(m, obj.mjOBJ_BODY, robot.root_body)

    # The fingers open, where the URDF's q = 0 is.
    open_q = {}
    linkage = info.get("linkage")
    if linkage:
        for f in linkage["fingers"]:
            open_q[f["joint"]["name"]] = float(f["q_open"])
    else:
        for f in info["fingers"]:
            open_q[f["joint"]["name"]] = float(f["open"])
    finger_qpos = {}
    for name, q in open_q.items():
        j = jid(grip.naming_prefix + name)
        finger_qpos[name] = (int(m.jnt_qposadr[j]), q)

    # Bodies below a joint that is not the arm's (the fingers and their linkage), and moving ones.
    arm_set = set(arm_j)
    def path(b):
        while b > 0:
            yield b
            b = int(m.body_parentid[b])
    def joints_of(b):
        return range(int(m.body_jntadr[b]), int(m.body_jntadr[b]) + int(m.body_jntnum[b]))
    finger_bodies = [b for b in range(1, m.nbody)
                     if any(j not in arm_set for x in path(b) for j in joints_of(x))]
    moving = [b for b in range(1, m.nbody) if any(m.body_jntnum[x] > 0 for x in path(b))]
    name_of = lambda b: mujoco.mj_id2name(m, obj.mjOBJ_BODY, b)
    zeroed = []
    if not finger_mass:
        zeroed += finger_bodies
    if not dropped_mass:
        prefixed = {robot.naming_prefix + n for n in opts.get("drop_bodies", ())}
        for b in range(1, m.nbody):
            if any(name_of(x) in prefixed for x in path(b)):
                zeroed.append(b)
    for b in zeroed:
        m.body_mass[b] = 0.0
        m.body_inertia[b] = 0.0

    lo, hi = m.jnt_range[arm_j, 0].copy(), m.jnt_range[arm_j, 1].copy()
    unlimited = ~m.jnt_limited[arm_j].astype(bool)
    lo[unlimited], hi[unlimited] = -math.pi, math.pi
    rng = np.random.default_rng(seed)
    qs = [np.array(robot.init_qpos, dtype=float)] + [rng.uniform(lo, hi) for _ in range(configs)]
    cases = []
    for q in qs:
        mujoco.mj_resetData(m, d)
        d.qpos[qadr] = q
        for adr, v in finger_qpos.values():
            d.qpos[adr] = v
        mujoco.mj_forward(m, d)
        rb, pb = d.xmat[base].reshape(3, 3), d.xpos[base]
        jp, jr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
        mujoco.mj_jacSite(m, d, jp, jr, site)
        full = np.zeros((m.nv, m.nv))
        mujoco.mj_fullM(m, full, d.qM)
        grav = d.qfrc_bias[vadr]  # at rest: gravity only
        cases.append(dict(q=q.tolist(),
                          position=(rb.T @ (d.site_xpos[site] - pb)).tolist(),
                          rotation=(rb.T @ d.site_xmat[site].reshape(3, 3)).tolist(),
                          jacobian=np.vstack([rb.T @ jp[:, vadr], rb.T @ jr[:, vadr]]).tolist(),
                          mass_matrix=full[np.ix_(vadr, vadr)].tolist(), gravity=grav.tolist()))
    # Gravity is the world's; in the base's frame it is the same only if the base is not turned.
    base_rot = d.xmat[base].reshape(3, 3)
    if np.abs(base_rot - np.eye(3)).max() > 1e-12:
        raise SystemExit(f"robosuite's {robot.root_body} is turned in the world; gravity would differ")
    return dict(arm=arm, gripper=gripper, robosuite=robosuite.__version__, mujoco=mujoco.__version__,
                arm_joints=arm_names, finger_open={k: v for k, (_, v) in finger_qpos.items()},
                linkage=bool(linkage), massless=sorted(name_of(b) for b in set(zeroed)),
                moving_mass=float(sum(m.body_mass[b] for b in moving)), cases=cases)


def mujoco_numbers(args, arm, gripper):
    """mujoco_side here if robosuite and mujoco import here, else in --mujoco-python."""
    kw = dict(configs=args.configs, seed=args.seed, finger_mass=not args.no_finger_mass,
              dropped_mass=not args.no_dropped_mass)
    if args.mujoco_python is None:
        if importlib.util.find_spec("mujoco") is None or importlib.util.find_spec("robosuite") is None:
            raise SystemExit("robosuite and mujoco do not import in this Python; install them here "
                             "(pip install robosuite==1.5.2 mujoco==3.3.7) or name a Python that has them "
                             "with --mujoco-python PY")
        return mujoco_side(arm, gripper, **kw)
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "mujoco.json")
        cmd = [args.mujoco_python, os.path.join(HERE, "compare_mujoco.py"), "--mujoco-side", out,
               "--arm", arm, "--gripper", gripper, "--configs", str(args.configs), "--seed", str(args.seed)]
        cmd += ["--no-finger-mass"] * args.no_finger_mass + ["--no-dropped-mass"] * args.no_dropped_mass
        done = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        if done.returncode != 0:
            raise SystemExit(f"the MuJoCo side ({args.mujoco_python}) failed:\n{done.stderr.strip()}")
        with open(out) as f:
            return json.load(f)


# ---------------------------------------------------------------------------------------------
# The URDF side (Pinocchio) and the comparison.

def pinocchio_side(urdf, ref, finger_mass=True):
    """The URDF in Pinocchio at the MuJoCo side's configurations: per configuration the
    differences, and the moving masses."""
    import pinocchio as pin

    with open(urdf) as f:
        xml = f.read().replace("<capsule ", "<cylinder ")
    model = pin.buildModelFromXML(xml)
    names = list(model.names)
    missing = [n for n in ref["arm_joints"] if n not in names]
    if missing:
        raise SystemExit(f"{urdf} has no joints {missing} (robosuite's arm joints)")
    if not model.existFrame("grip_point"):
        raise SystemExit(f"{urdf} has no frame grip_point")
    arm_ids = [model.getJointId(n) for n in ref["arm_joints"]]
    massless = []
    if not finger_mass:
        for j in range(1, model.njoints):
            if j not in arm_ids:
                model.inertias[j] = pin.Inertia.Zero()
                massless.append(names[j])
    data = model.createData()
    frame = model.getFrameId("grip_point")
    vidx = [model.joints[j].idx_v for j in arm_ids]
    rows = []
    for c in ref["cases"]:
        q = pin.neutral(model)
        for j, v in zip(arm_ids, c["q"]):
            jm = model.joints[j]
            if jm.nq == 1:
                q[jm.idx_q] = v
            elif jm.nq == 2:  # a continuous joint: cos, sin
                q[jm.idx_q:jm.idx_q + 2] = math.cos(v), math.sin(v)
            else:
                raise SystemExit(f"{urdf}: joint {names[j]} has {jm.nq} positions")
        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacements(model, data)
        pose = data.oMf[frame]
        jac = pin.computeFrameJacobian(model, data, q, frame, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)[:, vidx]
        mass = pin.crba(model, data, q)
        mass = np.triu(mass) + np.triu(mass, 1).T
        grav = pin.computeGeneralizedGravity(model, data, q)[vidx]
        ours = dict(position=pose.translation, rotation=pose.rotation, jacobian=jac,
                    mass_matrix=mass[np.ix_(vidx, vidx)], gravity=grav)
        row = {}
        for key, ref_key in (("grip_position", "position"), ("grip_rotation", "rotation"), ("jacobian", "jacobian"),
                             ("mass_matrix", "mass_matrix"), ("gravity", "gravity")):
            theirs = np.asarray(c[ref_key])
            row[key] = (float(np.abs(ours[ref_key] - theirs).max()), float(np.abs(theirs).max()))
        rows.append(row)
    moving = float(sum(model.inertias[j].mass for j in range(1, model.njoints)))
    return dict(rows=rows, moving_mass=moving, massless=massless, pinocchio=pin.__version__)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0],
                                 epilog="See the module's docstring for what is compared and how.")
    ap.add_argument("robot", nargs="?", choices=sorted(mjcf_to_urdf.ROBOTS),
                    help="a shipped robot (mjcf_to_urdf's ROBOTS); or give --arm and --gripper")
    ap.add_argument("--arm", help=f"robosuite's arm: {', '.join(mjcf_to_urdf.ARMS)}")
    ap.add_argument("--gripper", help=f"robosuite's gripper: {', '.join(mjcf_to_urdf.GRIPPERS)}")
    ap.add_argument("--urdf", help="the URDF to check (default robots/NAME.urdf)")
    ap.add_argument("--configs", type=int, default=11, help="random arm configurations after init_qpos (11)")
    ap.add_argument("--seed", type=int, default=35, help="numpy default_rng seed of the configurations (35)")
    ap.add_argument("--no-finger-mass", action="store_true", help="make the finger bodies massless on both sides")
    ap.add_argument("--no-dropped-mass", action="store_true",
                    help="make the bodies the converter drops (drop_bodies) massless in MuJoCo")
    ap.add_argument("--tolerance", type=float, default=1e-8, help="largest kinematics difference passed (1e-8)")
    ap.add_argument("--json", help="write the results here")
    ap.add_argument("--mujoco-python", help="a Python with robosuite and mujoco, to run the MuJoCo side in")
    ap.add_argument("--mujoco-side", metavar="OUT", help=argparse.SUPPRESS)  # that side, to a JSON file
    args = ap.parse_args(argv)
    arm, gripper, name = robot_names(args, ap)
    if args.configs < 0:
        ap.error("--configs is a count")

    if args.mujoco_side:
        ref = mujoco_side(arm, gripper, args.configs, args.seed, not args.no_finger_mass, not args.no_dropped_mass)
        with open(args.mujoco_side, "w") as f:
            json.dump(ref, f)
        return 0

    urdf = args.urdf or os.path.join(mjcf_to_urdf.repo_root(), "robots", f"{name}.urdf")
    if not os.path.isfile(urdf):
        raise SystemExit(f"{urdf} does not exist; write it with arbor.tools.mjcf_to_urdf, or give --urdf")
    if importlib.util.find_spec("pinocchio") is None:
        raise SystemExit("Pinocchio does not import in this Python (pip install pin); it reads the URDF")
    ref = mujoco_numbers(args, arm, gripper)
    ours = pinocchio_side(urdf, ref, finger_mass=not args.no_finger_mass)

    results = {}
    for key, _, _ in QUANTITIES[:-1]:
        diffs = [r[key][0] for r in ours["rows"]]
        results[key] = dict(max_abs=max(diffs), scale=max(r[key][1] for r in ours["rows"]), per_config=diffs)
    results["moving_mass"] = dict(max_abs=abs(ours["moving_mass"] - ref["moving_mass"]),
                                  scale=ref["moving_mass"], urdf=ours["moving_mass"], mujoco=ref["moving_mass"])

    print(f"{name}: {shown(urdf)} against robosuite {ref['robosuite']}'s {arm} with {gripper} "
          f"(MuJoCo {ref['mujoco']}, Pinocchio {ours['pinocchio']}), armature 0")
    print(f"  {len(ref['cases'])} configurations: init_qpos and {args.configs} from seed {args.seed}; "
          f"fingers open (MuJoCo {ref['finger_open']}, URDF q = 0)"
          + ("" if not ref["linkage"] else "; the linkage's other joints at 0"))
    if ref["massless"]:
        print(f"  massless in MuJoCo: {', '.join(ref['massless'])}")
    if ours["massless"]:
        print(f"  massless in the URDF: the links of {', '.join(ours['massless'])}")
    w = max(len(what) for _, what, _ in QUANTITIES) + 2
    print(f"  {'quantity':<{w}}{'max abs diff':>14}{'largest value':>15}  unit")
    for key, what, unit in QUANTITIES:
        r = results[key]
        print(f"  {what:<{w}}{r['max_abs']:>14.3g}{r['scale']:>15.4g}  {unit}")
    print(f"  moving mass: URDF {ours['moving_mass']:.6g} kg, MuJoCo {ref['moving_mass']:.6g} kg")

    bad = [k for k in KINEMATICS if not results[k]["max_abs"] <= args.tolerance]  # (NaN is bad)
    ok = not bad
    if args.json:
        with open(args.json, "w") as f:
            json.dump(dict(robot=name, arm=arm, gripper=gripper, urdf=shown(urdf),
                           robosuite=ref["robosuite"], mujoco=ref["mujoco"], pinocchio=ours["pinocchio"],
                           seed=args.seed, configs=[c["q"] for c in ref["cases"]], arm_joints=ref["arm_joints"],
                           finger_open_mujoco=ref["finger_open"], finger_mass=not args.no_finger_mass,
                           dropped_mass=not args.no_dropped_mass, massless_mujoco=ref["massless"],
                           massless_urdf=ours["massless"], tolerance=args.tolerance, kinematics_ok=ok,
                           results=results), f, indent=1)
            f.write("\n")
        print("wrote", args.json)
    if not ok:
        what = dict((k, w) for k, w, _ in QUANTITIES)
        for k in bad:
            per = results[k]["per_config"]
            print(f"KINEMATICS DIFFER: the {what[k]} differs by {results[k]['max_abs']:.3g} (> {args.tolerance:g}), "
                  f"the most at configuration {int(np.nanargmax(per))} (0 is init_qpos)", file=sys.stderr)
        print(f"{shown(urdf)} does not place the grip point as robosuite's {arm} with {gripper} does: "
              "its joints or frames are not robosuite's", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
