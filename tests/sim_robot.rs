//! The robot in Rapier against the robot layer: the same poses, exact joint torques (the joint
//! accelerations Rapier produces are M⁻¹τ of our independently checked mass matrix), and
//! gravity compensation that holds the arm still.

use std::path::Path;
use std::sync::Arc;

use arbor::robot::{GRAVITY, Model};
use arbor::sim::{SimParams, World};
use nalgebra::{DVector, Isometry3, Translation3, UnitQuaternion};

// The reference's start pose, fingers half closed (away from their joint limits).
const Q0: [f64; 9] = [0.0, -1.18, 0.0, 2.18, 0.0, 0.57, -1.57, 0.01, 0.01];

fn setup(gravity: bool) -> (Arc<Model>, World, arbor::sim::RobotId, Isometry3<f64>) {
    setup_with(gravity, |_| {})
}

fn setup_with(
    gravity: bool,
    edit: impl FnOnce(&mut Model),
) -> (Arc<Model>, World, arbor::sim::RobotId, Isometry3<f64>) {
    let mut model = Model::from_urdf(Path::new("robots/sawyer.urdf")).unwrap();
    edit(&mut model);
    let model = Arc::new(model);
    let mut p = SimParams::default();
    if !gravity {
        p.gravity = [0.0; 3];
    }
    let mut w = World::new(&p);
    let base = Isometry3::from_parts(
        Translation3::new(-0.56, 0.0, 0.912),
        UnitQuaternion::identity(),
    );
    let r = w.add_robot(model.clone(), &base, &Q0, 1.0);
    (model, w, r, base)
}

#[test]
fn rapier_places_every_link_where_the_model_does() {
    let (model, w, r, base) = setup(true);
    let poses = model.forward(&base, &Q0);
    for i in 0..model.dof() {
        let p = w.link_pose(r, i);
        assert!(
            (p.translation.vector - poses.bodies[i].translation.vector).norm() < 1e-5,
            "body {i}"
        );
        assert!(
            p.rotation.angle_to(&poses.bodies[i].rotation) < 1e-5,
            "body {i}"
        );
    }
    let s = w.robot_state(r);
    for (i, q0) in Q0.iter().enumerate().take(model.dof()) {
        assert!((s.q[i] - q0).abs() < 1e-6, "joint {i}: {}", s.q[i]);
    }
}

#[test]
fn joint_torques_are_applied_exactly() {
    // From rest without gravity or joint damping, one step of torque τ gives q̇ = dt M⁻¹ τ with
    // M our mass matrix (checked against Pinocchio). (Rapier folds damping into its implicit
    // step, which is why it is off here.)
    let (model, mut w, r, base) =
        setup_with(false, |m| m.bodies.iter_mut().for_each(|b| b.damping = 0.0));
    let tau = [3.0, -2.0, 1.5, 1.0, 0.3, -0.2, 0.1, 0.5, -0.5];
    w.set_joint_torques(r, &tau);
    w.step();
    let s = w.robot_state(r);
    let poses = model.forward(&base, &Q0);
    let dt = w.dt_s();
    let m = model.mass_matrix(&poses);
    let expected = m.lu().solve(&DVector::from_row_slice(&tau)).unwrap() * dt;
    let got = DVector::from_row_slice(&s.qd);
    let rel = (&got - &expected).norm() / expected.norm();
    assert!(
        rel < 1e-4,
        "relative error {rel:.2e}\n got {got}\n expected {expected}"
    );
}

#[test]
fn gravity_compensation_holds_the_arm_still() {
    let (model, mut w, r, base) = setup(true);
    for _ in 0..500 {
        let s = w.robot_state(r);
        let g = model.gravity_torques(&model.forward(&base, &s.q), &GRAVITY);
        w.set_joint_torques(r, g.as_slice());
        w.step();
    }
    let s = w.robot_state(r);
    let drift =
        s.q.iter()
            .zip(Q0)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
    assert!(drift < 2e-3, "largest joint drift over 1 s: {drift} rad");
}
