"""Writes a URDF of the Air Hockey Challenge's KUKA LBR iiwa14 with its rod and mallet, for arbor.

Not part of CI. robots/iiwa14_hockey.urdf was made with
  python3 python/arbor/tools/ahc_iiwa_urdf.py --mallet-inertia joint --mallet-shape none --arm-collision none
(numpy only; see docs/hockey.md#the-7-dof-iiwa14). Options: [--ahc DIR] [--out FILE]
[--mallet-inertia rigid|joint|none] [--mallet-shape cylinder|sphere|none] [--arm-collision fit|none]. DIR is the installed `air_hockey_challenge` package (default
/work/ahc/air_hockey_challenge). The challenge's files are read at run time, never copied:
- environments/data/iiwas/iiwa1.xml: robot 1's bodies from `iiwa_1/base` down (body pos/quat,
  hinge axes and ranges, damping, inertials (fullinertia / diaginertia + quat), the mallet's
  collision cylinder `iiwa_1/ee`), and the motor ctrlranges (joint effort). iiwa_only.xml is the
  same arm without the mallet body; iiwa1.xml is read because it has the mallet.
- environments/iiwas/env_base.py: env_info["robot"]["joint_vel_limit"] (deg/s in the code).
- the meshes the MJCF names (environments/data/iiwas/assets/link_0..6.stl, EE_arm.stl) and, for
  link_7 (whose visual link_7.stl is missing from the install), meshes/collision/link_7.stl,
  each bounded by primitives with arbor's converter's fitting (python/arbor/tools/mjcf_to_urdf.py
  fit_mesh): per mesh the least volume of {box, capsule} x {1, 2 pieces}. The challenge's arm has
  no collision geometry at all (every arm geom is class "vis"); these shapes are for arbor only.

The result (links `base`, `link_1`..`link_7`, `striker_joint_link`, `striker_mallet`, `mallet`):
- joints `joint_1`..`joint_7` revolute (the MJCF's names without `iiwa_1/`), ranges from the MJCF,
  velocity limits from env_base.py, effort from the motors' ctrlrange, damping from the MJCF
  (frictionloss and armature (0.01 on joint 7) are not written: URDF has no place for them).
- `striker_joint_link`: fixed to link_7 at the MJCF's +0.585 on its z, its inertial (0.1 kg). This
  is the challenge's end effector (kinematics.py link_to_xml_name "ee"), the universal joint's
  centre, which its FK and constraints use and which sits 0.0645 above the table.
- `striker_mallet`: the challenge's two passive universal-joint hinges (striker_joint_1 about y,
  striker_joint_2 about x) become one FIXED joint, at the two angles that make the mallet hang
  vertical (its z straight down) at the challenge's start configuration Q0. The challenge's
  plugin re-levels the mallet every step; with the fixed joint the mallet tilts with the rod's
  change of direction away from Q0 (compare_iiwa14.py quantifies it). Its collision cylinder
  (radius 0.04815, height 0.06, centre 0.0505 along the mallet's z) as the MJCF's `iiwa_1/ee`.
  Inertial by --mallet-inertia: `rigid` (default) the MJCF's (0.283 kg, COM 0.0683 along the
  mallet's z, diag 0.005) rigidly at those angles; `joint` the 0.283 kg as a point mass at the
  universal joint's centre (how a mallet that is held at a fixed world orientation loads the arm:
  it only translates, so the joint passes m(a - g) and no torque; the MJCF's 0.005 kg m^2 is a
  placeholder); `none` no mallet mass (the challenge's robot-only control model, iiwa_only.xml).
  Shape by --mallet-shape: `cylinder` (default) the MJCF's, rigid at those angles (it leans with
  the rod away from q0); `sphere` a sphere of the mallet's radius centred at the universal joint,
  which no lean moves (the scene must then put the puck's contact height at the joint's, 0.0645).
- `mallet`: a massless frame fixed to `striker_mallet` at its origin: the universal joint's centre
  (exactly striker_joint_link's position, whatever the universal joint's angles), oriented as the
  mallet (z down at Q0). The mallet cylinder's centre is 0.0505 below it, its face 0.0805 below.
"""
import argparse
import math
import os
import re
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mjcf_to_urdf as m2u  # noqa: E402  (arbor's converter: MJCF reading, mesh fits, URDF text)

Q0 = np.array([0, -0.1960673452, 0, -1.8436389809, 0, 0.9704222379, 0])  # env_single.py IK result
PREFIX = "iiwa_1/"


def velocity_limits(ahc):
    src = open(os.path.join(ahc, "environments/iiwas/env_base.py")).read()
    m = re.search(r'"joint_vel_limit":\s*np\.array\(\[\[([^\]]*)\],\s*\[([^\]]*)\]\]\)\s*/\s*180\.?\s*\*\s*np\.pi', src)
    if not m:
        raise SystemExit("env_base.py: joint_vel_limit not found")
    hi = [float(x) for x in m.group(2).split(",")]
    return [math.radians(x) for x in hi]


def rot_axis(axis, a):
    x, y, z = np.asarray(axis, float) / np.linalg.norm(axis)
    c, s = math.cos(a), math.sin(a)
    k = np.array([[0, -z, y], [z, 0, -x], [-y, x, 0]])
    return np.eye(3) + s * k + (1 - c) * k @ k


def chain(mj):
    """The arm's bodies from iiwa_1/base, as a list (body, joint or None), parent before child."""
    root = [b for b in mj.bodies() if b["name"] == PREFIX + "base"][0]
    out = []

    def go(b):
        out.append(b)
        for c in b["children"]:
            go(c)
    go(root)
    return out


def fk_rot(bodies, q):
    """Rotation of each body in the base frame at arm joints q (striker joints at 0)."""
    R, Rs, i = np.eye(3), {}, 0
    for b in bodies:
        R = R @ b["tf"][:3, :3]
        if b["joints"] and not b["name"].endswith("striker_mallet"):
            R = R @ rot_axis(b["joints"][0]["axis"], q[i])
            i += 1
        Rs[b["name"]] = R.copy()
    return Rs


def vertical_angles(R7):
    """(a, b): striker_joint_1 about y then striker_joint_2 about x making the mallet's z = -z_base."""
    v = R7.T @ np.array([0, 0, -1.0])
    b = math.asin(-v[1])
    a = math.atan2(v[0], v[2])
    return a, b


def mesh_shapes(path, t_geom):
    tris = m2u.load_stl(path)
    best = None
    for kind in ("box", "capsule"):
        for pieces in (1, 2):
            fit = m2u.fit_mesh(tris, kind, pieces)
            vol = sum(s["volume"] for s in fit)
            if best is None or vol < best[0] - 1e-12:
                best = (vol, fit, kind, pieces)
    for s in best[1]:
        s["tf"] = t_geom @ s["tf"]
    return best[1], best[2], best[3], best[0]


def build(ahc, mallet_inertia="rigid", mallet_shape="cylinder", arm_collision="fit"):
    data = os.path.join(ahc, "environments/data/iiwas")
    xml = os.path.join(data, "iiwa1.xml")
    mj = m2u.Mjcf(xml)
    bodies = chain(mj)
    names = [b["name"] for b in bodies]
    assert names[:8] == [PREFIX + n for n in ["base"] + [f"link_{i}" for i in range(1, 8)]], names
    assert names[8:] == [PREFIX + "striker_joint_link", PREFIX + "striker_mallet"], names
    vel = velocity_limits(ahc)
    act = mj.actuators()
    # Mesh per body (the MJCF's vis geoms; ElementTree for their mesh names and pos).
    root = mj.root
    meshfile = {m.get("name"): m.get("file") for m in root.find("asset").findall("mesh")}
    meshdir = os.path.join(data, root.find("compiler").get("meshdir", "."))
    body_meshes = {}
    for el in root.iter("body"):
        for g in el.findall("geom"):
            if g.get("type") == "mesh":
                f = os.path.join(meshdir, meshfile[g.get("mesh")])
                if not os.path.exists(f):  # link_7.stl: missing from the install; use the collision mesh
                    f = os.path.join(data, "meshes/collision", meshfile[g.get("mesh")])
                pos = m2u.numbers(g.get("pos", "0 0 0"))
                body_meshes.setdefault(el.get("name"), []).append((f, m2u.tf(pos)))
    Rs = fk_rot(bodies, Q0)
    a, b = vertical_angles(Rs[PREFIX + "link_7"])
    R_mallet = rot_axis(bodies[9]["joints"][0]["axis"], a) @ rot_axis(bodies[9]["joints"][1]["axis"], b)

    links, joints, notes = [], [], []
    for k, body in enumerate(bodies):
        name = body["name"][len(PREFIX):]
        shapes = []
        if name != "striker_mallet":
            for f, t in (body_meshes.get(body["name"], []) if arm_collision == "fit" else []):
                if "mallet" in os.path.basename(f):
                    continue
                fit, kind, pieces, vol = mesh_shapes(f, t)
                shapes += fit
                notes.append(f"{name}: {os.path.relpath(f, data)} -> {pieces} {kind}(es), {vol*1e3:.3f} L")
        else:
            for g in body["geoms"]:
                assert g.get("type") == "cylinder"
                r, h = m2u.numbers(g["size"])
                if mallet_shape == "none":  # the scene adds the mallet's disc (docs/hockey.md)
                    continue
                if mallet_shape == "sphere":  # orientation-free: a sphere of the mallet's radius at the joint's centre
                    shapes.append(dict(kind="sphere", tf=np.eye(4), radius=r))
                    continue
                # urdf cylinder along z of its origin
                shapes.append(dict(kind="cylinder", tf=m2u.tf(m2u.numbers(g.get("pos", "0 0 0"))), radius=r, length=2 * h))
        inertial = body["inertial"]
        if name == "base":
            inertial = None  # welded to the world; its mass (MuJoCo infers 5.69 kg from the mesh) moves nothing
        if name == "striker_mallet":
            mass, com, I = inertial
            if mallet_inertia == "joint":
                inertial = (mass, np.zeros(3), np.eye(3) * 1e-6)
            elif mallet_inertia == "none":
                inertial = None
        links.append(dict(name=name, inertial=inertial, shapes=shapes))
        if k == 0:
            continue
        parent = bodies[k - 1]["name"][len(PREFIX):]
        if name == "striker_mallet":
            joints.append(dict(name="striker_mount", type="fixed", parent=parent, child=name,
                               tf=m2u.tf(body["tf"][:3, 3], body["tf"][:3, :3] @ R_mallet)))
        elif body["joints"]:
            (j,) = body["joints"]
            i = int(name.split("_")[1]) - 1
            joints.append(dict(name=j["name"][len(PREFIX):], type="revolute", parent=parent, child=name, tf=body["tf"],
                               axis=j["axis"], lower=j["range"][0], upper=j["range"][1],
                               effort=act[j["name"]]["ctrlrange"][1], velocity=vel[i], damping=j["damping"] or 0.0))
        else:
            joints.append(dict(name=name + "_mount", type="fixed", parent=parent, child=name, tf=body["tf"]))
    links.append(dict(name="mallet", inertial=None, shapes=[]))
    joints.append(dict(name="mallet_mount", type="fixed", parent="striker_mallet", child="mallet", tf=np.eye(4)))
    return links, joints, (a, b), notes, xml


def link_xml(link):
    out = ""
    if link["inertial"] is not None:
        mass, com, I = link["inertial"]
        I = m2u.clean(I)
        out += (f'\n    <inertial>{m2u.origin(m2u.tf(com))}<mass value="{m2u.fmt(mass)}"/>'
                f'<inertia ixx="{m2u.fmt(I[0,0])}" ixy="{m2u.fmt(I[0,1])}" ixz="{m2u.fmt(I[0,2])}" '
                f'iyy="{m2u.fmt(I[1,1])}" iyz="{m2u.fmt(I[1,2])}" izz="{m2u.fmt(I[2,2])}"/></inertial>')
    for s in link["shapes"]:
        if s["kind"] == "box":
            g = f'<box size="{" ".join(m2u.fmt(x) for x in s["size"])}"/>'
        elif s["kind"] == "sphere":
            g = f'<sphere radius="{m2u.fmt(s["radius"])}"/>'
        elif s["kind"] == "cylinder":
            g = f'<cylinder radius="{m2u.fmt(s["radius"])}" length="{m2u.fmt(s["length"])}"/>'
        else:
            g = f'<capsule radius="{m2u.fmt(s["radius"])}" length="{m2u.fmt(s["length"])}"/>'
        out += f'\n    <collision>{m2u.origin(s["tf"])}<geometry>{g}</geometry></collision>'
    return f'  <link name="{link["name"]}">{out}\n  </link>' if out else f'  <link name="{link["name"]}"/>'


def main(argv=None):
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--ahc", default="/work/ahc/air_hockey_challenge")
    ap.add_argument("--out", default=os.path.join(here, "..", "..", "..", "robots", "iiwa14_hockey.urdf"))
    ap.add_argument("--mallet-inertia", choices=("rigid", "joint", "none"), default="rigid")
    ap.add_argument("--mallet-shape", choices=("cylinder", "sphere", "none"), default="cylinder",
                    help="sphere: radius 0.04815 centred at the universal joint (the same whatever the rod's lean); "
                         "none: no collision shape (arbor's hockey scene adds a vertical disc under the joint)")
    ap.add_argument("--arm-collision", choices=("fit", "none"), default="fit",
                    help="fit: primitives fitted to the meshes; none: as the challenge, whose arm collides with nothing")
    args = ap.parse_args(argv)
    links, joints, (a, b), notes, xml = build(args.ahc, args.mallet_inertia, args.mallet_shape, args.arm_collision)
    head = (f"<?xml version=\"1.0\"?>\n<!-- Generated by arbor.tools.ahc_iiwa_urdf from the Air Hockey Challenge's\n"
            f"     {os.path.relpath(xml, args.ahc)} and environments/iiwas/env_base.py (read at run time).\n"
            f"     KUKA LBR iiwa14 with the 0.585 m rod and the mallet. The universal joint is fixed at\n"
            f"     striker_joint_1 = {a:.6f}, striker_joint_2 = {b:.6f} rad: the mallet vertical at the start pose\n"
            f"     q0 = {' '.join(f'{x:.10g}' for x in Q0)}. Mallet inertia: {args.mallet_inertia}, shape: {args.mallet_shape}, arm collision: {args.arm_collision}.\n"
            f"     `mallet` = the universal joint's centre (the challenge's EE striker_joint_link), z along the mallet.\n"
            + (f"     Arm collision shapes (fitted to the meshes; the challenge's arm has none):\n" if notes else "     No arm collision shapes: the challenge's arm collides with nothing.\n")
            + "".join(f"       {n}\n" for n in notes) + "-->\n")
    body = "\n".join([link_xml(l) for l in links] + [m2u.joint_xml(j) for j in joints])
    text = head + '<robot name="iiwa14_hockey">\n' + body + "\n</robot>\n"
    with open(args.out + ".tmp", "w") as f:
        f.write(text)
    os.replace(args.out + ".tmp", args.out)
    print(f"wrote {args.out}: universal joint fixed at ({a:.6f}, {b:.6f}) rad, mallet inertia {args.mallet_inertia}")
    for n in notes:
        print(" ", n)


if __name__ == "__main__":
    main()
