//! A robot in the world: one Rapier multibody (reduced coordinates) rooted on a fixed base, and
//! exact joint torques. Rapier has no generalised-force call, so a joint torque τ about world
//! axis a is applied as +τa on the child link and −τa on the parent (a prismatic force as equal
//! and opposite forces at one point): ancestors then feel nothing, exactly.

use std::sync::Arc;

use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use rapier3d::prelude::*;

use super::convert::{pose, vec};
use crate::robot::{JointKind, Model, ShapeKind};

/// A robot's joint state, in the model's joint order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RobotState {
    /// Joint positions, rad or m.
    pub q: Vec<f64>,
    /// Joint velocities, rad/s or m/s.
    pub qd: Vec<f64>,
}

/// The Rapier sets a robot is built into: the world's, lent for the build.
pub(crate) struct Sets<'a> {
    pub(crate) bodies: &'a mut RigidBodySet,
    pub(crate) colliders: &'a mut ColliderSet,
    pub(crate) multibody_joints: &'a mut MultibodyJointSet,
}

pub(crate) struct SimRobot {
    pub(crate) model: Arc<Model>,
    pub(crate) base: RigidBodyHandle,
    /// Rigid body of each model body.
    pub(crate) links: Vec<RigidBodyHandle>,
    /// Colliders of each model body.
    pub(crate) colliders: Vec<Vec<ColliderHandle>>,
    /// Multibody link id and first generalized coordinate of each model body.
    pub(crate) link_ids: Vec<usize>,
    pub(crate) dofs: Vec<usize>,
    pub(crate) tau: Vec<f64>,
}

/// The rotation taking +x onto `axis` (Rapier's revolute and prismatic joints act along the
/// joint frame's x).
fn x_onto(axis: &Vector3<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::rotation_between(&Vector3::x(), axis).unwrap_or_else(|| {
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI)
    })
}

fn collider(kind: &ShapeKind) -> ColliderBuilder {
    match *kind {
        ShapeKind::Box([x, y, z]) => {
            ColliderBuilder::cuboid(x as f32 / 2.0, y as f32 / 2.0, z as f32 / 2.0)
        }
        ShapeKind::Capsule { radius, length } => {
            ColliderBuilder::capsule_z(length as f32 / 2.0, radius as f32)
        }
        // URDF cylinders stand along z, Rapier's along y.
        ShapeKind::Cylinder { radius, length } => {
            ColliderBuilder::cylinder(length as f32 / 2.0, radius as f32)
        }
        ShapeKind::Sphere(r) => ColliderBuilder::ball(r as f32),
    }
}

/// Rapier mass properties from a body's mass, centre of mass and inertia about it (body frame),
/// diagonalised in f64 here rather than in f32 inside parry.
fn mass_properties(
    mass: f64,
    com: &Vector3<f64>,
    inertia: &nalgebra::Matrix3<f64>,
) -> MassProperties {
    let eig = inertia.symmetric_eigen();
    let mut axes = eig.eigenvectors;
    let mut moments = eig.eigenvalues;
    if axes.determinant() < 0.0 {
        axes.swap_columns(1, 2);
        moments.swap_rows(1, 2);
    }
    let frame = UnitQuaternion::from_matrix(&axes);
    let q = frame.quaternion();
    let rot = rapier3d::glamx::Quat::from_xyzw(q.i as f32, q.j as f32, q.k as f32, q.w as f32)
        .normalize();
    let principal = rapier3d::glamx::Vec3::new(
        moments[0].max(0.0) as f32,
        moments[1].max(0.0) as f32,
        moments[2].max(0.0) as f32,
    );
    MassProperties::with_principal_inertia_frame(vec(com), mass as f32, principal, rot)
}

fn robot_groups() -> InteractionGroups {
    InteractionGroups::new(
        Group::GROUP_2,
        Group::ALL.difference(Group::GROUP_2),
        InteractionTestMode::And,
    )
}

impl SimRobot {
    /// Builds the robot's bodies, colliders and multibody joints into a world's sets.
    pub(crate) fn build(
        sets: &mut Sets<'_>,
        model: Arc<Model>,
        base: &Isometry3<f64>,
        q0: &[f64],
        friction: f64,
    ) -> SimRobot {
        let poses = model.forward(base, q0);
        let base_rb = sets
            .bodies
            .insert(RigidBodyBuilder::fixed().pose(pose(base)).build());
        attach_shapes(sets, base_rb, &model.base_shapes, friction);
        let mut links = Vec::with_capacity(model.dof());
        let mut colliders = Vec::with_capacity(model.dof());
        for (i, b) in model.bodies.iter().enumerate() {
            let props = mass_properties(b.mass, &b.com, &b.inertia);
            let rb = RigidBodyBuilder::dynamic()
                .pose(pose(&poses.bodies[i]))
                .additional_mass_properties(props)
                .can_sleep(false)
                .build();
            let h = sets.bodies.insert(rb);
            colliders.push(attach_shapes(sets, h, &b.shapes, friction));
            // Rapier would only fold in the additional mass at the first step, after that step
            // had already used the bodies' (zero) collider masses.
            sets.bodies[h].recompute_mass_properties_from_colliders(sets.colliders);
            let parent = b.parent.map_or(base_rb, |p| links[p]);
            sets.multibody_joints
                .insert(parent, h, joint(b), true)
                .expect("a robot is a tree, so every joint fits the multibody");
            links.push(h);
        }
        let (link_ids, dofs) = start_multibody(sets, &links, &model, q0);
        SimRobot {
            tau: vec![0.0; model.dof()],
            model,
            base: base_rb,
            links,
            colliders,
            link_ids,
            dofs,
        }
    }
}

/// Attaches `shapes` to body `rb` as colliders of zero density (the body's mass properties come
/// from the URDF alone) in the robot's collision groups.
fn attach_shapes(
    w: &mut Sets<'_>,
    rb: RigidBodyHandle,
    shapes: &[crate::robot::Shape],
    friction: f64,
) -> Vec<ColliderHandle> {
    shapes
        .iter()
        .map(|s| {
            // Zero density: the body's mass properties come from the URDF alone.
            // A robot's links never collide with each other (their URDF shapes overlap at
            // the joints); they collide with everything else.
            let upright = match s.kind {
                ShapeKind::Cylinder { .. } => {
                    UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2)
                }
                _ => UnitQuaternion::identity(),
            };
            let c = collider(&s.kind)
                .position(pose(&(s.pose * upright)))
                .density(0.0)
                .friction(friction as f32)
                .restitution(0.0)
                .collision_groups(robot_groups());
            w.colliders.insert_with_parent(c.build(), rb, w.bodies)
        })
        .collect()
}

/// The multibody joint of body `b`: x along its axis, in the child at its origin and in the
/// parent at `origin`; its limits where the URDF gives them.
fn joint(b: &crate::robot::Body) -> GenericJoint {
    // Joint frame: x along the axis; in the child at its origin, in the parent at `origin`.
    let align = Isometry3::from_parts(nalgebra::Translation3::identity(), x_onto(&b.axis));
    let (mask, axis) = match b.kind {
        JointKind::Revolute => (JointAxesMask::LOCKED_REVOLUTE_AXES, JointAxis::AngX),
        JointKind::Prismatic => (JointAxesMask::LOCKED_PRISMATIC_AXES, JointAxis::LinX),
    };
    let mut jb = GenericJointBuilder::new(mask)
        .local_frame1(pose(&(b.origin * align)))
        .local_frame2(pose(&align))
        .contacts_enabled(false);
    if b.limits.lower.is_finite() && b.limits.upper.is_finite() {
        jb = jb.limits(axis, [b.limits.lower as f32, b.limits.upper as f32]);
    }
    jb.build()
}

/// Fixes the multibody's root to the base and starts it at `q0` with the URDF's joint damping;
/// each link's multibody id and degree of freedom.
fn start_multibody(
    sets: &mut Sets<'_>,
    links: &[RigidBodyHandle],
    model: &Model,
    q0: &[f64],
) -> (Vec<usize>, Vec<usize>) {
    let mut link_ids = Vec::with_capacity(model.dof());
    let mut dofs = Vec::with_capacity(model.dof());
    if let Some(&first) = links.first() {
        let index = sets
            .multibody_joints
            .rigid_body_link(first)
            .expect("link is in a multibody")
            .multibody;
        // Reading the root pose from the fixed base body turns Rapier's provisional free
        // root joint into a fixed one; only then are the generalized coordinates the arm's.
        sets.multibody_joints
            .get_multibody_mut(index)
            .expect("multibody")
            .forward_kinematics(sets.bodies, true);
        for &h in links {
            let id = sets
                .multibody_joints
                .rigid_body_link(h)
                .expect("link is in a multibody")
                .id;
            let mb = sets
                .multibody_joints
                .get_multibody(index)
                .expect("multibody");
            link_ids.push(id);
            dofs.push(mb.link(id).expect("link").assembly_id());
        }
        // Start at q0 with the URDF's joint damping (Rapier's default is 0.1 on every
        // angular DoF).
        let mb = sets
            .multibody_joints
            .get_multibody_mut(index)
            .expect("multibody");
        debug_assert_eq!(
            mb.ndofs(),
            model.dof(),
            "a fixed root leaves only the robot's joints"
        );
        let mut disp = vec![0.0f32; mb.ndofs()];
        for (i, b) in model.bodies.iter().enumerate() {
            disp[dofs[i]] = q0[i] as f32;
            mb.damping_mut()[dofs[i]] = b.damping as f32;
        }
        mb.apply_displacements(&disp);
        mb.forward_kinematics(sets.bodies, false);
        mb.update_rigid_bodies(sets.bodies, true);
    }
    (link_ids, dofs)
}
