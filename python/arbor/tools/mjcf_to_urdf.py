"""Writes a URDF for arbor from a robosuite robot model and its gripper model (MJCF).

Run: python3 -m arbor.tools.mjcf_to_urdf ROBOT [--robosuite PATH] [--out FILE]
  or python3 -m arbor.tools.mjcf_to_urdf --arm ARM --gripper GRIPPER [--name NAME] [...]
(numpy only; also by its path, python3 python/arbor/tools/mjcf_to_urdf.py, without arbor
installed). ROBOT is a key of ROBOTS below (panda, sawyer, ur5e, iiwa: an arm and a gripper
each); ARM a key of ARMS (robosuite's class names: Panda, Sawyer, UR5e, IIWA, Jaco, Kinova3) and
GRIPPER of GRIPPERS (PandaGripper, RethinkGripper, Robotiq85Gripper, Robotiq140Gripper). The URDF
goes to robots/NAME.urdf unless --out says otherwise; NAME is ROBOT, the ROBOTS key of that arm
and gripper, or ARM_GRIPPER in lower case (ur5e_panda). A pair this converter cannot do is
refused naming what is missing (docs/robots.md has the table of pairs).
PATH is robosuite's package directory (the one holding models/assets/); by default the installed
robosuite package, found without importing it. robosuite's files are read, never copied.

What is read: the bodies of the robot's worldbody and of the gripper's, the gripper's bodies
appended to the robot's hand body (robosuite's eef_name, `right_hand`) as robosuite's
ManipulatorModel.add_gripper does; body pos/quat; hinge and slide joints (axis, range, damping;
damping 0.1 where the file has none, robosuite's RobotModel default); inertials (pos, quat,
diaginertia or fullinertia); geoms that collide (contype or conaffinity non-zero, after the
file's default classes): box, sphere, capsule, cylinder, and meshes (see below); motor actuators'
ctrlrange (arm joint effort) and position actuators' ctrlrange and forcerange (finger travel and
effort). MuJoCo quaternions (w, x, y, z) become URDF roll-pitch-yaw, inertias full tensors.
The gripper's file is read in its robot's compiler angle (robosuite merges it into the robot's).
A hinge without a range becomes a continuous joint (Kinova3's).

Conventions, as robots/sawyer.urdf's:
- Links are robosuite's body names. A root link `base`, a fixed `base_mount` to the arm's first
  body, one revolute joint per arm hinge, the hand body on a fixed `<hand>_mount`, then
  `gripper_base` (the gripper's root body) on a fixed `gripper_mount`, and `grip_point` (the
  gripper's `eef` body, where robosuite's grip_site is: between the fingertip pads) on a fixed
  `grip_point_mount`, massless. Bodies without a joint other than those fold into their parent's
  link (their masses and collision shapes join it).
- `gripper_base` is the gripper's root body turned about its z so that its +y is the fingers'
  closing axis with the first finger (robosuite's left one) on +y; it closes toward -y. For the
  Sawyer that turn is 0; for the Panda it is +90 degrees (robosuite's `right_gripper` has its
  fingers on its x axis), which makes gripper_base parallel to `right_hand`. grip_point keeps
  robosuite's eef orientation.
- Fingers: one prismatic joint each, q = 0 fully open and positive closing (MuJoCo's ranges,
  which run the other way for one finger, are flipped and shifted), q from 0 to the travel: the
  part of the joint range that the finger's position actuator can command.
- Hinged fingers (the Robotiq 2F-85 and 2F-140): each finger a 4-bar, a hinge driven by its
  position actuator (the outer knuckle) carrying the pad's body (the inner finger) on a passive
  hinge, with a second bar (the inner knuckle) that closes the parallelogram. arbor's gripper is
  two pads closing along one axis, so each finger becomes one prismatic joint named as its
  driven hinge, its link the pad's body: the pad keeps its orientation (the passive hinge turned
  back by the driven angle, as the parallelogram does; the files' tendons and equalities, which
  tie the joints otherwise, are reported and not read), and the travel is the pad's move across
  the gripper over the actuator's range, computed from the file's kinematics (the 2F-85: 42.25 mm
  a finger, open gap 85.4 mm). Departure: the pad's arc becomes a straight closing path, through
  the pad's closed position (where robosuite puts the grip site); the open pad is really higher,
  toward the wrist (the 2F-85: 13.9 mm; 2 mm at a 40 mm grasp). The linkage's other bodies (the
  knuckles) lend their masses to their side's finger and lose their shapes (they turn; a finger
  link only slides). The second finger's joint carries <mimic> of the first, as documentation:
  robosuite drives both with one command; arbor's loader ignores mimic, so each is a joint.
  The fingers get the entry's finger_effort (the actuator's limit is a torque) and finger_damping.
  Any other jointed gripper (three fingers, joints off the pads' chains, hinges not parallel) is
  refused.
Departures from the MJCF, each for a reason:
- Finger inertias from a box: robosuite's mass and centre of mass (the finger body and its tip
  body together), the rotational inertia of a solid box, the box bounding the finger's collision
  shapes. robosuite's 0.005-0.01 kg m^2 placeholders are about 10^3 times a finger's.
- Cylinders become capsules of the same radius and length (smoother contacts), except where a
  robot's entry asks for the cylinder's bounding box.
- Collision meshes (arbor's loader takes primitives only) become primitives fitted to the mesh,
  where a robot's entry asks (`mesh_fit`): boxes in the mesh's own axes or capsules along one of
  them, each bounding its piece of the mesh (one piece, or two: the mesh cut by the plane across
  one of its axes that makes the two shapes' volumes least). They cover the mesh, more than it;
  they are not the mesh. Meshes not named there are dropped. (robosuite's Panda collides through
  meshes everywhere but at the finger pads; without this its arm, hand and fingers would have no
  shape at all.)
- Placeholder bodies (no joint, mass 1e-4 kg or less) lose their mass; their collision shapes stay.
- Bodies with collision geoms but no inertial, whose mass MuJoCo infers from the geoms (density
  1000, a mesh's convex hull): welded to the fixed base (UR5e's and IIWA's fixed_base_link) they
  fold in massless, since no joint moves them and the dynamics never see their mass; anywhere
  else they are refused, unless the entry gives the inertial (`inertials`: MuJoCo's inference
  read off robosuite's compiled model, the Robotiq 2F-140's root body), as this converter does
  not infer one.
- Velocity limits come from the robot's entry (MJCF has none): the maker's data sheet.
- Hinged fingers' damping from the gripper's entry (finger_damping: 100 N s/m, robosuite's slide
  fingers' value; the Robotiq's hinges have none, and an undamped finger chatters in arbor's world).
Kept as robosuite has them though they are not a real arm's: every mass and inertia but the
fingers' (the Panda's links carry round placeholders, e.g. 0.3 kg m^2 on a 3 kg link, and its
gripper body 0.09 kg m^2 at 0.17 m out), because robosuite's controllers and physics run on them.
Ignored: visual geoms, sites, cameras, sensors, armature, friction loss, contact parameters
(friction, solref, condim), joint `pos` other than 0 and bodies' euler/axisangle (both refused),
and robosuite's mount (the pedestal is not part of the robot: the scene places the base).
"""
import argparse
import importlib.util
import math
import os
import re
import struct
import sys
import xml.etree.ElementTree as ET

import numpy as np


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

# The arms, by robosuite's class name: the MJCF file (under robosuite/models/assets/), the hand
# body the gripper mounts on (robosuite's eef_name), velocity limits (MJCF has none: the maker's
# data sheet), and the departures particular to it: mesh_fit (geom name: (box or capsule, 1 or
# 2 pieces)), drop_bodies, drop_geoms, box_geoms (cylinders written as their bounding box),
# inertia_from_box (links whose inertia is their shapes' bounding box's), finger_inertial,
# inertials (body name: dict(mass, pos, quat, diaginertia) for a body the file gives none).
# An arm whose MJCF cannot be read here would be listed with `refused`, the reason.
ARMS = {
    "Panda": dict(
        robot="robots/panda/robot.xml",
        hand="right_hand",
        # Franka Emika Panda data sheet, rad/s.
        velocity=(2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61),
        # robosuite's Panda collides with meshes only. Two boxes bound each mesh more tightly than
        # one or two capsules (1.2-2.1 times its volume, against 1.8-3.6).
        mesh_fit={f"link{i}_collision": ("box", 2) for i in range(8)},
    ),
    "Sawyer": dict(
        robot="robots/sawyer/robot.xml",
        hand="right_hand",
        # Rethink's Sawyer URDF (intera), rad/s.
        velocity=(1.74, 1.328, 1.957, 1.957, 3.485, 3.485, 4.545),
        # No head (the display, 1.58 kg on right_l0), as robots/sawyer.urdf chose by hand.
        drop_bodies=("head",),
    ),
    "UR5e": dict(
        robot="robots/ur5e/robot.xml",
        hand="right_hand",
        # Universal Robots' UR5e data sheet: 180 deg/s at every joint.
        velocity=(3.14159265,) * 6,
        # robosuite's UR5e collides with meshes only (and a 1 cm box inside wrist3's mesh). Two
        # boxes bound each mesh in the least volume of one or two boxes or capsules (0.90-0.98
        # times one box's, 0.64-0.79 times one capsule's).
        mesh_fit={name: ("box", 2) for name in ["base_col", "shoulder_col", "upperarm_col", "forearm_col",
                                                 "wrist1_col", "wrist2_col", "wrist3_col"]},
        drop_geoms=("wrist3_col2",),
    ),
    "IIWA": dict(
        robot="robots/iiwa/robot.xml",
        hand="right_hand",
        # KUKA LBR iiwa 7 R800 data sheet: 98, 98, 100, 130, 140, 180, 180 deg/s.
        velocity=(1.71042267, 1.71042267, 1.74532925, 2.26892803, 2.44346095, 3.14159265, 3.14159265),
        # Meshes only; two boxes each, as the UR5e's (the least volume of the four fits but for
        # link_6, where one capsule is 4 % less).
        mesh_fit={f"link_{i}_collision": ("box", 2) for i in range(8)},
    ),
    "Jaco": dict(
        robot="robots/jaco/robot.xml",
        hand="right_hand",
        # Kinova's j2s7s300 URDF (kinova-ros): 36 deg/s for the first four joints, 48 for the wrist.
        velocity=(0.62831853,) * 4 + (0.83775804,) * 3,
        mesh_fit={name: ("box", 2) for name in ["base_collision", "s_collision", "ah1_collision", "ah2_collision",
                                                 "f_collision", "ws1_collision", "ws2_collision"]},
    ),
    "Kinova3": dict(
        robot="robots/kinova3/robot.xml",
        hand="right_hand",
        # Kinova's Gen3 URDF (kortex_description): 1.3963 rad/s large actuators, 1.2218 small.
        velocity=(1.3963,) * 4 + (1.2218,) * 3,
        mesh_fit={name: ("box", 2) for name in ["base_collision", "s_collision", "ha1_collision", "ha2_collision",
                                                 "f_collision", "w1_collision", "w2_collision", "b_collision"]},
    ),
}

# The grippers, by robosuite's class name: the MJCF file, the finger pad geoms (left, right: the
# gripper class's `_important_geoms` fingerpads), the fingers' velocity limit, m/s, and for a
# gripper whose fingers are hinged (a parallel linkage, below) each finger's force limit, N.
GRIPPERS = {
    "PandaGripper": dict(
        gripper="grippers/panda_gripper.xml",
        pads=("finger1_pad_collision", "finger2_pad_collision"),
        finger_velocity=0.2,  # franka_description's hand, m/s
        # Meshes everywhere but at the finger pads, fitted as the Panda arm's.
        mesh_fit={name: ("box", 2) for name in ["hand_collision", "finger1_collision", "finger2_collision"]},
    ),
    "RethinkGripper": dict(
        gripper="grippers/rethink_gripper.xml",
        pads=("l_fingerpad_g0", "r_fingerpad_g0"),
        finger_velocity=0.2,
        # What robots/sawyer.urdf (python/make_sawyer_urdf.py) chose by hand, kept so that this
        # reproduces it: the knuckle boxes g1 lie inside the gripper base's box and the fingertip
        # boxes duplicate the pads; the gripper base's cylinder as its bounding box and its
        # inertia (a 3e-8 kg m^2 placeholder) from that box; the fingers' centre of mass and
        # inertia box picked by hand.
        drop_geoms=("l_finger_g1", "r_finger_g1", "l_fingertip_g0", "r_fingertip_g0"),
        box_geoms=("gripper_base_col",),
        inertia_from_box=("gripper_base",),
        finger_inertial={"com": (0.0, 0.011, 0.05), "box": (0.01, 0.0135, 0.075)},
    ),
    "Robotiq85Gripper": dict(
        gripper="grippers/robotiq_gripper_85.xml",
        pads=("left_fingerpad_collision", "right_fingerpad_collision"),
        # Robotiq 2F-85 data sheet: closing speed 20-150 mm/s, grip force 20-235 N.
        finger_velocity=0.15,
        finger_effort=235.0,
        # The file's hinges have no damping; robosuite's slide fingers (Panda, Rethink) have 100
        # N s/m. Undamped, the 74 g finger squeezing at 10 N chatters in arbor's world and shakes
        # the held cube (the UR5e's stack: 66 of 100 at kp 1500; 100 of 100 with 10 or 100).
        finger_damping=100.0,
        # The base's mesh as two boxes, each inner finger's as one; the fingertip boxes lie
        # behind the pads (0.3 mm back), so the pads are what touches.
        mesh_fit={name: ("box", 2) for name in ["hand_collision", "left_inner_finger_collision",
                                                 "right_inner_finger_collision"]},
        drop_geoms=("left_fingertip_collision", "right_fingertip_collision"),
    ),
    "Robotiq140Gripper": dict(
        gripper="grippers/robotiq_gripper_140.xml",
        pads=("left_fingerpad_collision", "right_fingerpad_collision"),
        # Robotiq 2F-140 data sheet: closing speed 30-250 mm/s, grip force 10-125 N.
        finger_velocity=0.25,
        finger_effort=125.0,
        finger_damping=100.0,  # as the 2F-85's
        # Its root body collides but has no inertial: MuJoCo 3.3.7 infers one from the hand's
        # mesh (its convex hull at density 1000). Read off robosuite's compiled model
        # (body_mass, body_ipos, body_iquat, body_inertia), since this converter does not infer.
        inertials={"right_gripper": dict(mass=0.561562, pos=(6.29453e-05, 1.0767e-07, -0.0960734),
                                         quat=(0.706797, 0.0051479, 0.00513523, 0.707379),
                                         diaginertia=(5.02449e-04, 4.32899e-04, 3.47758e-04))},
        mesh_fit={name: ("box", 2) for name in ["hand_collision", "left_inner_finger_collision",
                                                 "right_inner_finger_collision"]},
        drop_geoms=("left_fingertip_collision", "right_fingertip_collision"),
    ),
}

# The robots shipped in robots/, each an arm and a gripper: `arbor.tools.mjcf_to_urdf NAME`
# writes robots/NAME.urdf.
ROBOTS = {
    "panda": ("Panda", "PandaGripper"),
    "sawyer": ("Sawyer", "RethinkGripper"),
    "ur5e": ("UR5e", "Robotiq85Gripper"),
    "iiwa": ("IIWA", "PandaGripper"),
}


def options(arm, gripper):
    """One robot's options: its arm's and its gripper's entries merged (mesh_fit and drop_geoms
    joined), with the file names."""
    if arm not in ARMS:
        raise SystemExit(f"arm {arm!r} is not known here; known: {', '.join(sorted(ARMS))}")
    if gripper not in GRIPPERS:
        raise SystemExit(f"gripper {gripper!r} is not known here; known: {', '.join(sorted(GRIPPERS))}")
    a, g = ARMS[arm], GRIPPERS[gripper]
    if "refused" in a:
        raise SystemExit(f"arm {arm}: {a['refused']}")
    opts = {**a, **g, "arm": arm, "gripper_name": gripper}
    opts["mesh_fit"] = {**a.get("mesh_fit", {}), **g.get("mesh_fit", {})}
    opts["drop_geoms"] = tuple(a.get("drop_geoms", ())) + tuple(g.get("drop_geoms", ()))
    return opts


PLACEHOLDER_MASS = 1e-4


# ---------------------------------------------------------------------------------------------
# Rotations and transforms (4x4 matrices).

def quat_to_matrix(w, x, y, z):
    n = math.sqrt(w * w + x * x + y * y + z * z)
    w, x, y, z = w / n, x / n, y / n, z / n
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])


def rpy_to_matrix(r, p, y):
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return rz @ ry @ rx


def matrix_to_rpy(m):
    # URDF: R = Rz(yaw) Ry(pitch) Rx(roll).
    sp = -m[2, 0]
    if abs(sp) < 1 - 1e-12:
        p = math.asin(sp)
        r = math.atan2(m[2, 1], m[2, 2])
        y = math.atan2(m[1, 0], m[0, 0])
    else:
        p = math.copysign(math.pi / 2, sp)
        r = 0.0
        y = math.atan2(-m[0, 1], m[1, 1])
    assert np.abs(rpy_to_matrix(r, p, y) - m).max() < 1e-9
    return r, p, y


def tf(pos=(0, 0, 0), rot=None):
    t = np.eye(4)
    t[:3, 3] = pos
    if rot is not None:
        t[:3, :3] = rot
    return t


def rot_z(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def clean(v):
    """Rounds away float noise (1e-15) so that zeros print as 0."""
    v = np.array(v, dtype=float)
    v[np.abs(v) < 1e-12] = 0.0
    return v


# ---------------------------------------------------------------------------------------------
# MJCF reading.

def numbers(s):
    return [float(x) for x in s.split()]


class Mjcf:
    """One MJCF file: its default classes and its bodies."""

    def __init__(self, path, angle=None):
        """`angle` overrides the file's compiler angle: robosuite merges a gripper's file (which
        says none, MuJoCo's default being degrees) into its robot's, whose angle then holds."""
        self.path = path
        self.root = ET.parse(path).getroot()
        comp = self.root.find("compiler")
        self.angle = angle or (comp.get("angle", "degree") if comp is not None else "degree")
        self.defaults = {}
        for d in self.root.findall("default"):
            self._read_defaults(d, {})

    def _read_defaults(self, el, inherited):
        cur = {tag: dict(a) for tag, a in inherited.items()}
        for child in el:
            if child.tag != "default":
                cur.setdefault(child.tag, {}).update(child.attrib)
        self.defaults[el.get("class", "main")] = cur
        for child in el:
            if child.tag == "default":
                self._read_defaults(child, cur)

    def attrs(self, el, childclass):
        cls = el.get("class", childclass)
        out = dict(self.defaults.get("main", {}).get(el.tag, {}))
        out.update(self.defaults.get(cls, {}).get(el.tag, {}))
        out.update(el.attrib)
        return out

    def bodies(self):
        return [self._body(b, "main") for b in self.root.find("worldbody").findall("body")]

    def _body(self, el, childclass):
        childclass = el.get("childclass", childclass)
        for bad in ("euler", "axisangle", "xyaxes", "zaxis"):
            if bad in el.attrib:
                raise SystemExit(f"{self.path}: body {el.get('name')}: {bad} is not supported (quat only)")
        body = dict(
            name=el.get("name"), file=self,
            tf=tf(numbers(el.get("pos", "0 0 0")), quat_to_matrix(*numbers(el.get("quat", "1 0 0 0")))),
            inertial=None, joints=[], geoms=[], children=[])
        for child in el:
            if child.tag == "inertial":
                a = child.attrib
                rot = quat_to_matrix(*numbers(a.get("quat", "1 0 0 0")))
                if "fullinertia" in a:
                    xx, yy, zz, xy, xz, yz = numbers(a["fullinertia"])
                    inertia = np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])
                else:
                    inertia = np.diag(numbers(a["diaginertia"]))
                body["inertial"] = (float(a["mass"]), np.array(numbers(a.get("pos", "0 0 0"))),
                                    rot @ inertia @ rot.T)
            elif child.tag == "joint":
                a = self.attrs(child, childclass)
                if np.abs(numbers(a.get("pos", "0 0 0"))).max() > 0:
                    raise SystemExit(f"{self.path}: joint {a.get('name')}: pos other than 0 is not supported")
                kind = a.get("type", "hinge")
                if kind not in ("hinge", "slide"):
                    raise SystemExit(f"{self.path}: joint {a.get('name')}: type {kind} is not supported")
                rng = numbers(a["range"]) if "range" in a else None
                if rng and kind == "hinge" and self.angle == "degree":
                    rng = [math.radians(x) for x in rng]
                body["joints"].append(dict(
                    name=a["name"], kind=kind, axis=np.array(numbers(a.get("axis", "0 0 1"))),
                    range=rng, damping=float(a["damping"]) if "damping" in a else None))
            elif child.tag == "geom":
                a = self.attrs(child, childclass)
                if int(a.get("contype", "1")) == 0 and int(a.get("conaffinity", "1")) == 0:
                    continue  # visual
                body["geoms"].append(a)
            elif child.tag == "body":
                body["children"].append(self._body(child, childclass))
        # A body with collision geoms and no inertial gets its mass from its geoms in MuJoCo
        # (density 1000). Welded to the fixed base it moves nothing; convert() checks which.
        body["inferred_mass"] = body["inertial"] is None and bool(body["geoms"])
        return body

    def actuators(self):
        out = {}
        act = self.root.find("actuator")
        for a in (act if act is not None else []):
            out[a.get("joint")] = dict(kind=a.tag, ctrlrange=numbers(a.get("ctrlrange", "0 0")),
                                       forcerange=numbers(a.get("forcerange")) if "forcerange" in a.attrib else None)
        return out

    def couplings(self):
        """Names of the joints tied by tendons or equality constraints (the file's own coupling
        of a linkage's joints; reported, not used)."""
        out = []
        for tag in ("tendon", "equality"):
            sec = self.root.find(tag)
            for el in (sec if sec is not None else []):
                tied = [j.get("joint") for j in el.findall("joint")] or [
                    el.get(k) for k in ("joint1", "joint2", "tendon1", "tendon2", "body1", "body2") if el.get(k)]
                out.append((tag, el.get("name"), tied))
        return out


def walk(body, parent_tf=np.eye(4)):
    """Yields (body, pose in the frame of the tree's root) with every joint at 0."""
    t = parent_tf @ body["tf"]
    yield body, t
    for c in body["children"]:
        yield from walk(c, t)


# ---------------------------------------------------------------------------------------------
# Meshes: binary or ASCII STL, and primitives bounding them.

def load_stl(path):
    data = open(path, "rb").read()
    if len(data) >= 84:
        n = struct.unpack("<I", data[80:84])[0]
        if len(data) == 84 + 50 * n:
            rec = np.frombuffer(data[84:], dtype=np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")]), count=n)
            return rec["v"].astype(float)
    verts = [float(x) for x in re.findall(rb"vertex\s+(\S+)\s+(\S+)\s+(\S+)", data) for x in x]
    return np.array(verts).reshape(-1, 3, 3)


def clip_points(tris, axis, c, side):
    """The vertices of the part of a closed mesh on one side of the plane x[axis] = c, with the
    points where its edges cross the plane: their convex hull is that part's."""
    v = tris.reshape(-1, 3)
    keep = v[(v[:, axis] - c) * side >= 0]
    a = np.concatenate([tris[:, 0], tris[:, 1], tris[:, 2]])
    b = np.concatenate([tris[:, 1], tris[:, 2], tris[:, 0]])
    da, db = a[:, axis] - c, b[:, axis] - c
    cross = da * db < 0
    t = (da[cross] / (da[cross] - db[cross]))[:, None]
    return np.unique(np.concatenate([keep, a[cross] + t * (b[cross] - a[cross])]), axis=0)


def bounding_box(p):
    lo, hi = p.min(0), p.max(0)
    return dict(kind="box", tf=tf((lo + hi) / 2), size=hi - lo, volume=float(np.prod(hi - lo)))


def hull_2d(q):
    """Points of the convex hull of 2-D points: the extreme one in each of 720 directions (the
    circle through them is checked against all points by the caller)."""
    ang = np.linspace(0, 2 * math.pi, 720, endpoint=False)
    d = np.stack([np.cos(ang), np.sin(ang)])
    return q[np.unique(np.argmax(q @ d, axis=0))]


def enclosing_circle(q):
    """The smallest circle enclosing 2-D points (Welzl, iteratively), as (centre, radius)."""
    q = hull_2d(q)
    q = q[np.random.default_rng(0).permutation(len(q))]

    def circle2(a, b):
        c = (a + b) / 2
        return c, np.linalg.norm(a - c)

    def circle3(a, b, c):
        d = 2 * (a[0] * (b[1] - c[1]) + b[0] * (c[1] - a[1]) + c[0] * (a[1] - b[1]))
        if abs(d) < 1e-18:
            pairs = [circle2(a, b), circle2(a, c), circle2(b, c)]
            return max(pairs, key=lambda x: x[1])
        sa, sb, sc = a @ a, b @ b, c @ c
        ux = (sa * (b[1] - c[1]) + sb * (c[1] - a[1]) + sc * (a[1] - b[1])) / d
        uy = (sa * (c[0] - b[0]) + sb * (a[0] - c[0]) + sc * (b[0] - a[0])) / d
        u = np.array([ux, uy])
        return u, np.linalg.norm(a - u)

    def outside(p, c, r):
        return np.linalg.norm(p - c) > r * (1 + 1e-12) + 1e-15

    c, r = q[0], 0.0
    for i in range(1, len(q)):
        if outside(q[i], c, r):
            c, r = q[i], 0.0
            for j in range(i):
                if outside(q[j], c, r):
                    c, r = circle2(q[i], q[j])
                    for k in range(j):
                        if outside(q[k], c, r):
                            c, r = circle3(q[i], q[j], q[k])
    return c, r


def bounding_capsule(p):
    """The smallest capsule bounding the points along x, y or z: its axis through the centre of
    the points' smallest enclosing circle across it, radius and ends just enough."""
    best = None
    for k in range(3):
        rest = [i for i in range(3) if i != k]
        q = p[:, rest]
        centre, _ = enclosing_circle(q)
        r2 = ((q - centre) ** 2).sum(1)
        radius = math.sqrt(r2.max())
        s = np.sqrt(np.maximum(radius * radius - r2, 0))
        t = p[:, k]
        lo, hi = (t + s).min(), (t - s).max()
        if hi < lo:
            lo = hi = (lo + hi) / 2
        length = hi - lo
        volume = math.pi * radius * radius * length + 4 / 3 * math.pi * radius ** 3
        if best is None or volume < best["volume"] - 1e-12:
            pos = np.zeros(3)
            pos[rest] = centre
            pos[k] = (lo + hi) / 2
            # Capsules run along z: turn z onto axis k.
            rot = [np.array([[0, 0, 1], [0, 1, 0], [-1, 0, 0]]), np.array([[1, 0, 0], [0, 0, 1], [0, -1, 0]]), np.eye(3)][k]
            best = dict(kind="capsule", tf=tf(pos, rot), radius=radius, length=length, volume=volume)
    return best


def fit_mesh(tris, kind, pieces):
    """Bounds the mesh by one shape, or by two: the mesh cut by the plane across one of its axes
    that makes the two bounding shapes' volumes least."""
    fit = bounding_box if kind == "box" else bounding_capsule
    pts = np.unique(tris.reshape(-1, 3), axis=0)
    if pieces == 1:
        return [fit(pts)]
    assert pieces == 2, "one or two pieces"
    best = None
    lo, hi = pts.min(0), pts.max(0)
    for axis in range(3):
        for c in np.linspace(lo[axis], hi[axis], 32)[1:-1]:
            a, b = fit(clip_points(tris, axis, c, -1)), fit(clip_points(tris, axis, c, +1))
            if best is None or a["volume"] + b["volume"] < best[0]:
                best = (a["volume"] + b["volume"], [a, b])
    return best[1]


# ---------------------------------------------------------------------------------------------
# Mass properties.

def combine(parts):
    """(mass, com, inertia about com) of a list of them, all in one frame."""
    m = sum(p[0] for p in parts)
    if m <= 0:
        return 0.0, np.zeros(3), np.zeros((3, 3))
    com = sum(p[0] * p[1] for p in parts) / m
    inertia = np.zeros((3, 3))
    for mi, ci, ii in parts:
        d = ci - com
        inertia += ii + mi * (d @ d * np.eye(3) - np.outer(d, d))
    return m, com, inertia


def box_inertia(m, size):
    sx, sy, sz = size
    return np.diag([m / 12 * (sy * sy + sz * sz), m / 12 * (sx * sx + sz * sz), m / 12 * (sx * sx + sy * sy)])


def shape_corners(s):
    """Points bounding a collision shape, in its link's frame."""
    t = s["tf"]
    if s["kind"] == "box":
        h = np.array(s["size"]) / 2
    elif s["kind"] == "sphere":
        h = np.full(3, s["radius"])
    else:
        h = np.array([s["radius"], s["radius"], s["length"] / 2 + s["radius"]])
    c = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]) * h
    return c @ t[:3, :3].T + t[:3, 3]


# ---------------------------------------------------------------------------------------------
# The conversion.

def geom_shapes(geom, body_file, link_tf, opts):
    """Collision shapes of one geom, in its link's frame."""
    name = geom.get("name", "")
    if name in opts.get("drop_geoms", ()):
        return []
    kind = geom.get("type", "sphere")
    size = numbers(geom.get("size", "0 0 0"))
    g = tf(numbers(geom.get("pos", "0 0 0")), quat_to_matrix(*numbers(geom.get("quat", "1 0 0 0"))))
    if "fromto" in geom:
        a, b = np.array(numbers(geom["fromto"])[:3]), np.array(numbers(geom["fromto"])[3:])
        z = (b - a) / np.linalg.norm(b - a)
        x = np.cross(z, [1, 0, 0] if abs(z[0]) < 0.9 else [0, 1, 0])
        x /= np.linalg.norm(x)
        g = tf((a + b) / 2, np.column_stack([x, np.cross(z, x), z]))
        size = [size[0], np.linalg.norm(b - a) / 2]
    t = link_tf @ g
    if kind == "sphere":
        return [dict(kind="sphere", tf=t, radius=size[0])]
    if kind == "box":
        return [dict(kind="box", tf=t, size=2 * np.array(size[:3]))]
    if kind in ("capsule", "cylinder"):
        if kind == "cylinder" and name in opts.get("box_geoms", ()):
            return [dict(kind="box", tf=t, size=np.array([2 * size[0], 2 * size[0], 2 * size[1]]))]
        return [dict(kind="capsule", tf=t, radius=size[0], length=2 * size[1])]
    if kind == "mesh":
        if name not in opts.get("mesh_fit", {}):
            return []
        shape_kind, pieces = opts["mesh_fit"][name]
        mesh = next(m for m in body_file.root.find("asset").findall("mesh") if m.get("name") == geom["mesh"])
        path = os.path.join(os.path.dirname(body_file.path), mesh.get("file"))
        scale = np.array(numbers(mesh.get("scale", "1 1 1")))
        out = []
        for s in fit_mesh(load_stl(path) * scale, shape_kind, pieces):
            s = dict(s, tf=t @ s["tf"], mesh=name)
            out.append(s)
        return out
    raise SystemExit(f"geom {name}: type {kind} is not supported")


def canonical(shape):
    """Writes boxes turned by a signed permutation as axis-aligned ones, spheres unturned, and
    capsules by the least rotation that takes z onto their axis."""
    t = shape["tf"].copy()
    r = t[:3, :3]
    if shape["kind"] == "sphere":
        t[:3, :3] = np.eye(3)
    elif shape["kind"] == "box" and np.all(np.isclose(np.abs(r), np.round(np.abs(r)), atol=1e-6)):
        perm = np.abs(np.round(r))
        shape = dict(shape, size=perm @ np.array(shape["size"]))
        t[:3, :3] = np.eye(3)
    elif shape["kind"] == "capsule":
        z = r[:, 2] / np.linalg.norm(r[:, 2])
        if z[2] < 0:
            z = -z
        v = np.cross([0, 0, 1], z)
        s, c = np.linalg.norm(v), z[2]
        if s < 1e-12:
            t[:3, :3] = np.eye(3)
        else:
            k = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
            t[:3, :3] = np.eye(3) + k + k @ k * ((1 - c) / (s * s))
    return dict(shape, tf=t)


class Link:
    def __init__(self, name):
        self.name = name
        self.masses = []
        self.shapes = []
        self.inertial = None  # (mass, com, inertia) once settled


def rot_axis(a, q):
    """The rotation by q about the axis a."""
    a = np.asarray(a, dtype=float) / np.linalg.norm(a)
    k = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + math.sin(q) * k + (1 - math.cos(q)) * k @ k


def parallel_linkage(gripper_root, grip, actuators, opts):
    """Replaces hinged fingers by prismatic ones (see the docstring's "Hinged fingers"), in the
    gripper's body tree; returns what it did per finger, or None for a gripper whose fingers
    slide already. Refuses, naming what is missing, a gripper that is neither."""
    gname, gfile = opts["gripper_name"], opts["gripper"]
    pose = {id(b): t for b, t in walk(gripper_root, np.linalg.inv(gripper_root["tf"]))}
    parent = {id(c): b for b, _ in walk(gripper_root) for c in b["children"]}

    def chain(body):
        out = []
        while body is not gripper_root:
            out.append(body)
            body = parent[id(body)]
        return out[::-1]

    holders = []
    for pad in opts["pads"]:
        found = [b for b, _ in walk(gripper_root) if any(g.get("name") == pad for g in b["geoms"])]
        if not found:
            raise SystemExit(f"gripper {gname}: {gfile} has no collision geom {pad} (the entry's pads)")
        holders.append(found[0])
    jointed = [[b for b in chain(h) if b["joints"]] for h in holders]
    kinds = [[j["kind"] for b in c for j in b["joints"]] for c in jointed]
    if all(k == ["slide"] for k in kinds):
        return None
    fingers = []
    for pad, h, c, k in zip(opts["pads"], holders, jointed, kinds):
        names = [j["name"] for b in c for j in b["joints"]]
        if k != ["hinge", "hinge"]:
            raise SystemExit(
                f"gripper {gname}: the pad {pad} hangs from the joints {names} ({', '.join(k) or 'none'}); "
                "this converter takes fingers on one slide joint each, or a parallel linkage: a hinge "
                "driven by a position actuator carrying the pad's body on one passive hinge")
        driven, passive = c
        jd, jp = driven["joints"][0], passive["joints"][0]
        act = actuators.get(jd["name"])
        if act is None or act["kind"] != "position":
            raise SystemExit(f"gripper {gname}: the pad {pad}'s first hinge {jd['name']} has no position "
                             "actuator; a parallel linkage is driven at its first hinge")
        if "finger_effort" not in opts:
            raise SystemExit(f"gripper {gname}: its fingers are hinged; its GRIPPERS entry must give "
                             "finger_effort (N: the actuator's limit is a torque)")
        t_d = pose[id(driven)]
        t_dp = np.linalg.inv(t_d) @ pose[id(passive)]
        a_d = jd["axis"] / np.linalg.norm(jd["axis"])
        a_p = jp["axis"] / np.linalg.norm(jp["axis"])
        s = float(a_d @ (t_dp[:3, :3] @ a_p))
        if abs(abs(s) - 1) > 1e-6:
            raise SystemExit(f"gripper {gname}: the hinges {jd['name']} and {jp['name']} are not parallel; "
                             "a parallel linkage turns its pad's body back by the driven angle")
        s = math.copysign(1.0, s)
        geom = next(g for g in h["geoms"] if g.get("name") == pad)
        pad_tf = (np.linalg.inv(pose[id(passive)]) @ pose[id(h)]
                  @ tf(numbers(geom.get("pos", "0 0 0")), quat_to_matrix(*numbers(geom.get("quat", "1 0 0 0")))))

        def body_at(q, t_d=t_d, a_d=a_d, t_dp=t_dp, a_p=a_p, s=s):
            # The passive hinge turned back by the driven angle: the pad's body keeps its turn.
            return t_d @ tf(rot=rot_axis(a_d, q)) @ t_dp @ tf(rot=rot_axis(a_p, -s * q))

        lo = max(jd["range"][0], act["ctrlrange"][0]) if jd["range"] else act["ctrlrange"][0]
        hi = min(jd["range"][1], act["ctrlrange"][1]) if jd["range"] else act["ctrlrange"][1]
        fingers.append(dict(pad=pad, driven=driven, passive=passive, holder=h, joint=jd, passive_joint=jp,
                            lo=lo, hi=hi, body_at=body_at, pad_tf=pad_tf, geom=geom))

    def pad_at(f, q):
        return (f["body_at"](q) @ f["pad_tf"])[:3, 3]

    mids = [pad_at(f, (f["lo"] + f["hi"]) / 2) for f in fingers]
    for i, f in enumerate(fingers):
        d = [np.linalg.norm(pad_at(f, q) - mids[1 - i]) for q in (f["lo"], f["hi"])]
        f["q_open"], f["q_closed"] = (f["lo"], f["hi"]) if d[0] > d[1] else (f["hi"], f["lo"])
    closing = pad_at(fingers[0], fingers[0]["q_open"]) - pad_at(fingers[1], fingers[1]["q_open"])
    closing /= np.linalg.norm(closing)
    for i, f in enumerate(fingers):
        u = -closing if i == 0 else closing  # toward the other finger
        p_open, p_closed = pad_at(f, f["q_open"]), pad_at(f, f["q_closed"])
        travel = float((p_closed - p_open) @ u)
        if travel <= 0:
            raise SystemExit(f"gripper {gname}: the pad {f['pad']} does not close over its actuator's range")
        f["travel"] = travel
        # The arc's departure from the straight path, which runs through the closed end.
        qs = np.linspace(f["q_open"], f["q_closed"], 201)
        off = [pad_at(f, q) - p_closed - ((pad_at(f, q) - p_closed) @ u) * u for q in qs]
        f["arc_offset"] = p_open - p_closed - ((p_open - p_closed) @ u) * u
        f["arc_max"] = max(float(np.linalg.norm(o)) for o in off)
        # The finger body at arbor's q = 0: turned as the pad's body always is, where the closed
        # pad is less the travel along u.
        t0 = f["body_at"](f["q_closed"]).copy()
        t0[:3, 3] -= travel * u
        f["tf0"] = t0

    # The linkage's other bodies: each hinged body nearest the gripper root (a driven hinge, an
    # inner knuckle) and what hangs from it, but the pads' bodies. Their masses join the finger
    # on their side (a finger's driven body its finger's, the others by where their hinge is);
    # their shapes are dropped: they turn, and a finger link only slides.
    tops = [b for b, _ in walk(gripper_root) if b["joints"] and not any(x["joints"] for x in chain(b)[:-1])]
    driving = [j["name"] for b, _ in walk(gripper_root) for j in b["joints"]
               if j["name"] in actuators and not any(j is f["joint"] for f in fingers)]
    if driving:
        raise SystemExit(f"gripper {gname}: the actuated joints {driving} drive neither pad; arbor's gripper "
                         "is two fingers closing along one axis")
    kept = {id(x) for f in fingers for x, _ in walk(f["passive"])}
    parts = [[], []]
    dropped = []
    for top in tops:
        side = next((i for i, f in enumerate(fingers) if f["driven"] is top), None)
        if side is None:
            side = 0 if pose[id(top)][:3, 3] @ closing > 0 else 1
        inv0 = np.linalg.inv(fingers[side]["tf0"])
        for b, _ in walk(top):
            if id(b) in kept:
                continue
            if b["inferred_mass"]:
                raise SystemExit(f"gripper {gname}: the linkage body {b['name']} has collision geoms "
                                 "but no inertial (MuJoCo infers its mass from them; this converter does not)")
            dropped.extend(g.get("name", "?") for g in b["geoms"])
            if b["inertial"] is not None:
                m, com, inertia = b["inertial"]
                t = inv0 @ pose[id(b)]
                parts[side].append((m, t[:3, :3] @ com + t[:3, 3], t[:3, :3] @ inertia @ t[:3, :3].T))
    for i, f in enumerate(fingers):
        u = -closing if i == 0 else closing
        jd = f["joint"]
        own = [f["passive"]["inertial"]] if f["passive"]["inertial"] is not None else []
        f["body"] = dict(f["passive"], tf=f["tf0"], inferred_mass=False,
                         inertial=combine(own + parts[i]) if own + parts[i] else None,
                         joints=[dict(name=jd["name"], kind="slide", axis=f["tf0"][:3, :3].T @ u,
                                      range=[0.0, f["travel"]], damping=opts.get("finger_damping", jd["damping"]))])
        actuators[jd["name"]] = dict(kind="position", ctrlrange=[0.0, f["travel"]],
                                     forcerange=[-opts["finger_effort"], opts["finger_effort"]])
    removed = {id(t) for t in tops}
    for b, _ in list(walk(gripper_root)):
        b["children"] = [c for c in b["children"] if id(c) not in removed]
    gripper_root["children"].extend(f["body"] for f in fingers)
    return dict(fingers=fingers, closing=closing, dropped=dropped, couplings=grip.couplings())


def convert(robot_name, robosuite_dir, opts=None):
    opts = opts or options(*ROBOTS[robot_name])
    assets = os.path.join(robosuite_dir, "models", "assets")
    arm = Mjcf(os.path.join(assets, opts["robot"]))
    if arm.angle != "radian":
        raise SystemExit(f"{arm.path}: compiler angle {arm.angle}; robosuite's robots use radian")
    grip = Mjcf(os.path.join(assets, opts["gripper"]), angle=arm.angle)
    actuators = {**arm.actuators(), **grip.actuators()}
    (root,) = arm.bodies()
    gripper_root, = grip.bodies()
    hands = [b for b, _ in walk(root) if b["name"] == opts["hand"]]
    if not hands:
        raise SystemExit(f"arm {opts['arm']}: {opts['robot']} has no body {opts['hand']} (the entry's hand)")
    hand = hands[0]
    eefs = [b for b, _ in walk(gripper_root) if b["name"] == "eef"]
    if not eefs:
        raise SystemExit(f"gripper {opts['gripper_name']}: {opts['gripper']} has no body eef (robosuite's grip site)")
    eef = eefs[0]
    for b, _ in list(walk(root)) + list(walk(gripper_root)):
        given = opts.get("inertials", {}).get(b["name"])
        if given:
            rot = quat_to_matrix(*given["quat"])
            b["inertial"] = (given["mass"], np.array(given["pos"]), rot @ np.diag(given["diaginertia"]) @ rot.T)
            b["inferred_mass"] = False
    linkage = parallel_linkage(gripper_root, grip, actuators, opts)
    hand["children"].append(gripper_root)

    # Bodies whose mass MuJoCo infers from their geoms: only where it moves nothing.
    def check_inferred(body, moving):
        moving = moving or bool(body["joints"])
        if body["inferred_mass"] and moving and body["name"] not in opts.get("drop_bodies", ()):
            raise SystemExit(f"{body['file'].path}: body {body['name']} has collision geoms but no inertial: MuJoCo "
                             "infers its mass from the geoms (density 1000), which this converter does not; "
                             "such a body is taken only welded to the fixed base, where its mass moves nothing")
        for c in body["children"]:
            check_inferred(c, moving)
    check_inferred(root, False)

    # The fingers: bodies of the gripper with a slide joint, in the order of the pads.
    poses = dict((b["name"], (b, t)) for b, t in walk(gripper_root, np.linalg.inv(gripper_root["tf"])))
    fingers = []
    for pad in opts["pads"]:
        holder = next(b for b, _ in walk(gripper_root) if any(g.get("name") == pad for g in b["geoms"]))
        finger = next(b for b, _ in walk(gripper_root) if b["joints"] and any(holder is d for d, _ in walk(b)))
        (j,) = finger["joints"]
        act = actuators.get(j["name"])
        if act is None or act["kind"] != "position" or not act["forcerange"]:
            raise SystemExit(f"gripper {opts['gripper_name']}: the finger joint {j['name']} has no position "
                             "actuator with a forcerange (its travel and effort)")
        lo, hi = max(j["range"][0], act["ctrlrange"][0]), min(j["range"][1], act["ctrlrange"][1])
        geom = next(g for g in holder["geoms"] if g.get("name") == pad)
        # Pad centre in the gripper root's frame as a function of q, and the pad's half-size.
        holder_in_finger = next(t for d, t in walk(finger, np.linalg.inv(finger["tf"])) if d is holder)
        pad_tf = holder_in_finger @ tf(numbers(geom.get("pos", "0 0 0")), quat_to_matrix(*numbers(geom.get("quat", "1 0 0 0"))))
        fingers.append(dict(body=finger, joint=j, lo=lo, hi=hi, pad_tf=pad_tf,
                            pad_half=np.array(numbers(geom["size"])), actuator=act))
    finger_ids = {id(f["body"]) for f in fingers}
    others = [j["name"] for b, _ in walk(gripper_root) if id(b) not in finger_ids for j in b["joints"]]
    if others:
        raise SystemExit(f"gripper {opts['gripper_name']}: joints {others} are neither a pad's finger nor "
                         "part of a parallel linkage; arbor's gripper is two fingers closing along one axis")

    def pad_centre(f, q):
        t = poses[f["body"]["name"]][1] @ tf(f["joint"]["axis"] * q) @ f["pad_tf"]
        return t[:3, 3], t[:3, :3]

    def half_along(f, rot, u):
        return float(np.abs(rot.T @ u) @ f["pad_half"])

    mids = [pad_centre(f, (f["lo"] + f["hi"]) / 2)[0] for f in fingers]
    for i, f in enumerate(fingers):
        other = mids[1 - i]
        d = [np.linalg.norm(pad_centre(f, q)[0] - other) for q in (f["lo"], f["hi"])]
        f["open"], f["closed"] = (f["lo"], f["hi"]) if d[0] > d[1] else (f["hi"], f["lo"])
        f["travel"] = abs(f["closed"] - f["open"])

    def gap(which):
        (c0, r0), (c1, r1) = (pad_centre(f, f[which]) for f in fingers)
        u = (c0 - c1) / np.linalg.norm(c0 - c1) if which == "open" else closing
        return float((c0 - c1) @ u - half_along(fingers[0], r0, u) - half_along(fingers[1], r1, u))

    c0, c1 = pad_centre(fingers[0], fingers[0]["open"])[0], pad_centre(fingers[1], fingers[1]["open"])[0]
    closing = (c0 - c1) / np.linalg.norm(c0 - c1)
    if abs(closing[2]) > 1e-6:
        raise SystemExit(f"gripper {opts['gripper_name']}: its open pads lie {closing[2]:+.3g} apart along the "
                         "gripper's z per unit of their distance; arbor's fingers close across the gripper's z")
    theta = math.atan2(closing[1], closing[0]) - math.pi / 2
    quarter = round(theta / (math.pi / 2)) * math.pi / 2
    if abs(theta - quarter) < 1e-4:
        theta = quarter
    turn = tf(rot=rot_z(theta))  # gripper_base in the gripper root's frame
    untwist = np.linalg.inv(turn)
    gripper_info = dict(theta=theta, open_gap=gap("open"), closed_gap=gap("closed"),
                        fingers=fingers, closing_in_root=closing)

    links, joints = [], []
    finger_of = {id(f["body"]): f for f in fingers}
    arm_joints = []

    def new_link(name):
        link = Link(name)
        links.append(link)
        return link

    def add_body(body, link, t):
        """Folds the body's mass and collision shapes into `link` at pose t (body in link)."""
        if body["inertial"] is not None:
            m, com, inertia = body["inertial"]
            if m > PLACEHOLDER_MASS:
                r = t[:3, :3]
                link.masses.append((m, r @ com + t[:3, 3], r @ inertia @ r.T))
        for g in body["geoms"]:
            link.shapes.extend(geom_shapes(g, body["file"], t, opts))

    def visit(body, parent_link, t, depth):
        name = body["name"]
        if name in opts.get("drop_bodies", ()):
            assert not any(b["joints"] for b, _ in walk(body)), name
            return
        if body["joints"]:
            (j,) = body["joints"]
            link = new_link(name)
            if id(body) in finger_of:
                f = finger_of[id(body)]
                axis = j["axis"] / np.linalg.norm(j["axis"])
                origin = t @ tf(axis * f["open"])
                joints.append(dict(name=j["name"], type="prismatic", parent=parent_link.name, child=name,
                                   tf=origin, axis=axis * math.copysign(1, f["closed"] - f["open"]),
                                   lower=0.0, upper=f["travel"],
                                   effort=max(abs(x) for x in f["actuator"]["forcerange"]),
                                   velocity=opts["finger_velocity"], damping=j["damping"] or 0.0))
                if linkage and f is fingers[1]:
                    joints[-1]["mimic"] = fingers[0]["joint"]["name"]
            else:
                act = actuators.get(j["name"])
                if act is None or act["kind"] != "motor":
                    raise SystemExit(f"arm {opts['arm']}: joint {j['name']} has no motor actuator "
                                     "(its torque limit); robosuite's arms drive every joint by torque")
                if len(arm_joints) >= len(opts["velocity"]):
                    raise SystemExit(f"arm {opts['arm']}: more joints than the entry's {len(opts['velocity'])} velocity limits")
                arm_joints.append(j["name"])
                kind = "revolute" if j["kind"] == "hinge" else "prismatic"
                if j["range"] is None and kind == "prismatic":
                    raise SystemExit(f"arm {opts['arm']}: slide joint {j['name']} has no range")
                joints.append(dict(name=j["name"], type=kind if j["range"] else "continuous",
                                   parent=parent_link.name, child=name, tf=t, axis=j["axis"],
                                   lower=j["range"][0] if j["range"] else None,
                                   upper=j["range"][1] if j["range"] else None,
                                   effort=max(abs(x) for x in act["ctrlrange"]),
                                   velocity=opts["velocity"][len(arm_joints) - 1],
                                   damping=0.1 if j["damping"] is None else j["damping"]))
            t_here = np.eye(4)
        elif depth == 0:
            link, t_here = new_link("base"), np.eye(4)
        elif depth == 1 or body is hand or body is gripper_root or body is eef:
            lname, jname, t_joint = name, f"{name}_mount", t
            if depth == 1:
                jname = "base_mount"
            if body is gripper_root:
                lname, jname, t_joint = "gripper_base", "gripper_mount", t @ turn
            if body is eef:
                lname, jname = "grip_point", "grip_point_mount"
                if body["inertial"] and body["inertial"][0] > 0:
                    raise SystemExit("the gripper's eef body has mass; grip_point must be massless")
            link = new_link(lname)
            joints.append(dict(name=jname, type="fixed", parent=parent_link.name, child=lname, tf=t_joint))
            t_here = untwist if body is gripper_root else np.eye(4)
        else:
            link, t_here = parent_link, t
        add_body(body, link, t_here)
        for c in body["children"]:
            visit(c, link, t_here @ c["tf"], depth + 1)

    visit(root, None, root["tf"], 0)

    # Settle mass properties, with the departures.
    by_name = {l.name: l for l in links}
    for link in links:
        link.shapes = [canonical(s) for s in link.shapes]
        link.inertial = combine(link.masses)
    boxed = set(opts.get("inertia_from_box", ()))
    for i, f in enumerate(fingers):
        link = by_name[f["body"]["name"]]
        m, com, _ = link.inertial
        over = opts.get("finger_inertial")
        if over:
            side = 1 if i == 0 else -1
            com = np.array(over["com"]) * np.array([1, side, 1])
            link.inertial = (m, com, box_inertia(m, over["box"]))
        else:
            boxed.add(link.name)
    for name in boxed:
        link = by_name[name]
        pts = np.concatenate([shape_corners(s) for s in link.shapes])
        m, com, _ = link.inertial
        link.inertial = (m, com, box_inertia(m, pts.max(0) - pts.min(0)))
    info = dict(gripper_info, arm_joints=arm_joints, links=links, joints=joints,
                finger_joints=[f["joint"]["name"] for f in fingers], linkage=linkage)
    return info


# ---------------------------------------------------------------------------------------------
# Writing.

def fmt(x):
    return f"{float(x):.9g}"


def origin(t):
    r, p, y = matrix_to_rpy(t[:3, :3])
    x = clean(t[:3, 3])
    r, p, y = clean([r, p, y])
    return f'<origin xyz="{fmt(x[0])} {fmt(x[1])} {fmt(x[2])}" rpy="{r:.12g} {p:.12g} {y:.12g}"/>'


def link_xml(link):
    m, com, i = link.inertial
    body = ""
    if m > 0:
        i = clean(i)
        body += (f'<inertial>{origin(tf(com))}<mass value="{fmt(m)}"/>'
                 f'<inertia ixx="{fmt(i[0,0])}" ixy="{fmt(i[0,1])}" ixz="{fmt(i[0,2])}" iyy="{fmt(i[1,1])}" iyz="{fmt(i[1,2])}" izz="{fmt(i[2,2])}"/></inertial>')
    for s in link.shapes:
        if s["kind"] == "box":
            g = f'<box size="{" ".join(fmt(x) for x in s["size"])}"/>'
        elif s["kind"] == "sphere":
            g = f'<sphere radius="{fmt(s["radius"])}"/>'
        else:
            g = f'<capsule radius="{fmt(s["radius"])}" length="{fmt(s["length"])}"/>'
        body += f'<collision>{origin(s["tf"])}<geometry>{g}</geometry></collision>'
    return f'  <link name="{link.name}">{body}</link>' if body else f'  <link name="{link.name}"/>'


def joint_xml(j):
    out = f'  <joint name="{j["name"]}" type="{j["type"]}"><parent link="{j["parent"]}"/><child link="{j["child"]}"/>{origin(j["tf"])}'
    if j["type"] != "fixed":
        a = clean(j["axis"])
        out += (f'<axis xyz="{fmt(a[0])} {fmt(a[1])} {fmt(a[2])}"/>'
                + (f'<limit lower="{fmt(j["lower"])}" upper="{fmt(j["upper"])}" ' if j["lower"] is not None else '<limit ')
                + f'effort="{fmt(j["effort"])}" velocity="{fmt(j["velocity"])}"/>'
                f'<dynamics damping="{fmt(j["damping"])}"/>')
    if "mimic" in j:
        out += f'<mimic joint="{j["mimic"]}" multiplier="1" offset="0"/>'
    return out + "</joint>"


def robosuite_version(path):
    m = re.search(r'__version__\s*=\s*"([^"]+)"', open(os.path.join(path, "__init__.py")).read())
    return m.group(1) if m else "unknown"


def write(robot_name, info, robosuite_dir, out, command=None):
    opts = info["opts"]
    lines = ['<?xml version="1.0"?>',
             f'<!-- Generated by arbor.tools.mjcf_to_urdf {command or robot_name} from robosuite {robosuite_version(robosuite_dir)}\'s '
             f'{opts["robot"]} and {opts["gripper"]}. -->',
             f'<robot name="{robot_name}">']
    joint_to = {j["child"]: j for j in info["joints"]}
    for link in info["links"]:
        lines.append(link_xml(link))
        if link.name in joint_to:
            lines.append(joint_xml(joint_to[link.name]))
    lines.append("</robot>")
    with open(out + ".tmp", "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(out + ".tmp", out)


def summary(robot_name, info):
    f0, f1 = info["fingers"]
    mass = sum(l.inertial[0] for l in info["links"])
    print(f"{robot_name}: arm joints {info['arm_joints']}")
    print(f"  finger joints {info['finger_joints']}, travel {f0['travel']:.6g} / {f1['travel']:.6g} m")
    print(f"  pad gap open {info['open_gap']:.6g} m, fully closed {info['closed_gap']:.6g} m")
    print(f"  gripper_base is the gripper root turned {math.degrees(info['theta']):.6g} deg about z; closes along its y")
    print(f"  total mass {mass:.6g} kg; effort limits "
          f"{[j['effort'] for j in info['joints'] if j['name'] in info['arm_joints']]}")
    lk = info.get("linkage")
    if lk:
        for f in lk["fingers"]:
            off = f["arc_offset"]
            print(f"  {f['joint']['name']}: a parallel linkage, {f['joint']['name']} {f['q_open']:.4g} -> "
                  f"{f['q_closed']:.4g} rad moves the pad {f['travel'] * 1000:.4g} mm across and "
                  f"{np.linalg.norm(off) * 1000:.4g} mm along the fingers (the arc's height change; "
                  f"the straight path runs through the closed end)")
        print(f"  the linkage's shapes dropped: {lk['dropped']}")
        for tag, name, js in lk["couplings"]:
            print(f"  the file's {tag} {name} ties {js} (not read: the pads are kept parallel)")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("robot", nargs="?", choices=sorted(ROBOTS),
                    help="a shipped robot (an arm and a gripper, ROBOTS); or give --arm and --gripper")
    ap.add_argument("--arm", help=f"robosuite's arm: {', '.join(ARMS)}")
    ap.add_argument("--gripper", help=f"robosuite's gripper: {', '.join(GRIPPERS)}")
    ap.add_argument("--name", help="the robot's name (default ROBOT, or ARM_GRIPPER in lower case)")
    ap.add_argument("--robosuite", help="robosuite's package directory (default: the installed one)")
    ap.add_argument("--out", help="URDF to write (default robots/NAME.urdf)")
    args = ap.parse_args(argv)
    if args.robot and (args.arm or args.gripper):
        ap.error("give ROBOT, or --arm and --gripper, not both")
    if args.robot:
        arm, gripper = ROBOTS[args.robot]
        name, command = args.name or args.robot, args.robot
    elif args.arm and args.gripper:
        arm, gripper = args.arm, args.gripper
        preset = next((k for k, v in ROBOTS.items() if v == (arm, gripper)), None)
        name = args.name or preset or f"{arm}_{gripper.replace('Gripper', '')}".lower()
        # (no "--" in an XML comment)
        command = preset if preset and not args.name else f"for arm {arm} and gripper {gripper}"
    else:
        ap.error("give ROBOT, or --arm and --gripper")
    path = args.robosuite
    if path is None:
        spec = importlib.util.find_spec("robosuite")
        if spec is None or not spec.submodule_search_locations:
            sys.exit("robosuite is not installed here; pass --robosuite PATH (its package directory)")
        path = list(spec.submodule_search_locations)[0]
    out = args.out or os.path.join(repo_root(), "robots", f"{name}.urdf")
    opts = options(arm, gripper)
    info = convert(name, path, opts)
    info["opts"] = opts
    write(name, info, path, out, command)
    summary(name, info)
    print("wrote", os.path.normpath(out))


if __name__ == "__main__":
    main()
