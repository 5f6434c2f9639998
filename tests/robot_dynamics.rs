//! The robot layer against independent numbers: the reference's forward-kinematics check and
//! golden values from Pinocchio (tests/fixtures/sawyer_pinocchio.json, made by
//! arbor.tools.make_dynamics_fixture), plus Jacobians against finite differences of kinematics.

use std::path::Path;

use arbor::robot::{GRAVITY, Model};
use nalgebra::{DMatrix, Isometry3, Translation3, UnitQuaternion, Vector3};

fn sawyer() -> Model {
    Model::from_urdf(Path::new("robots/sawyer.urdf")).expect("sawyer.urdf loads")
}

fn base() -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(-0.56, 0.0, 0.912),
        UnitQuaternion::identity(),
    )
}

#[test]
fn the_model_has_seven_arm_joints_and_two_fingers() {
    let m = sawyer();
    let joints: Vec<&str> = m.bodies.iter().map(|b| b.joint.as_str()).collect();
    assert_eq!(
        joints,
        [
            "right_j0",
            "right_j1",
            "right_j2",
            "right_j3",
            "right_j4",
            "right_j5",
            "right_j6",
            "l_finger_joint",
            "r_finger_joint"
        ]
    );
    let total = m.base_mass + m.bodies.iter().map(|b| b.mass).sum::<f64>();
    // Masses of the reference: base, links l0..l6, gripper base, two fingers.
    let reference =
        2.0687 + 5.3213 + 4.505 + 1.745 + 2.5097 + 1.1136 + 1.5625 + 0.3292 + 0.3 + 2.0 * 0.03;
    assert!((total - reference).abs() < 1e-9, "{total}");
}

#[test]
// 1.1283 is the reference's hand height, not 2/√π.
#[allow(clippy::approx_constant)]
fn grip_point_at_the_start_pose_matches_the_reference() {
    // ../shared/reference/stack-robosuite.md: grip point (-0.1103, 0.1603, 1.0193) and hand
    // (-0.1104, 0.1603, 1.1283) at q = [0, -1.18, 0, 2.18, 0, 0.57, -1.57].
    let m = sawyer();
    let q = [0.0, -1.18, 0.0, 2.18, 0.0, 0.57, -1.57, 0.0, 0.0];
    let poses = m.forward(&base(), &q);
    let grip = m
        .frame_pose(&poses, m.frame("grip_point").unwrap())
        .translation
        .vector;
    let hand = m
        .frame_pose(&poses, m.frame("right_hand").unwrap())
        .translation
        .vector;
    assert!(
        (grip - Vector3::new(-0.1103, 0.1603, 1.0193)).norm() < 2e-4,
        "grip {grip}"
    );
    assert!(
        (hand - Vector3::new(-0.1104, 0.1603, 1.1283)).norm() < 2e-4,
        "hand {hand}"
    );
    // The gripper points down.
    let down = m
        .frame_pose(&poses, m.frame("gripper_base").unwrap())
        .rotation
        * Vector3::z();
    assert!(down.z < -0.99, "gripper axis {down}");
}

fn matrix(v: &serde_json::Value) -> DMatrix<f64> {
    let rows: Vec<Vec<f64>> = serde_json::from_value(v.clone()).unwrap();
    DMatrix::from_fn(rows.len(), rows[0].len(), |i, j| rows[i][j])
}

fn vector(v: &serde_json::Value) -> Vec<f64> {
    serde_json::from_value(v.clone()).unwrap()
}

#[test]
fn kinematics_and_dynamics_match_pinocchio() {
    against_pinocchio(&sawyer(), "tests/fixtures/sawyer_pinocchio.json");
}

/// The Panda, generated from robosuite's MJCF by arbor.tools.mjcf_to_urdf, against Pinocchio
/// reading the same URDF (tests/fixtures/panda_pinocchio.json).
#[test]
fn the_panda_matches_pinocchio() {
    let m = Model::from_urdf(Path::new("robots/panda.urdf")).expect("panda.urdf loads");
    let joints: Vec<&str> = m.bodies.iter().map(|b| b.joint.as_str()).collect();
    assert_eq!(
        joints,
        [
            "joint1",
            "joint2",
            "joint3",
            "joint4",
            "joint5",
            "joint6",
            "joint7",
            "finger_joint1",
            "finger_joint2"
        ]
    );
    against_pinocchio(&m, "tests/fixtures/panda_pinocchio.json");
}

fn against_pinocchio(m: &Model, fixture: &str) {
    let fixture: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(fixture).unwrap()).unwrap();
    // Pinocchio's joint order, mapped onto ours by name.
    let names: Vec<String> = serde_json::from_value(fixture["joints"].clone()).unwrap();
    let idx: Vec<usize> = names
        .iter()
        .map(|n| m.joint_index(n).unwrap_or_else(|| panic!("joint {n}")))
        .collect();
    let n = m.dof();
    let frame = m.frame("grip_point").unwrap();
    let cases = fixture["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 12);
    for (k, c) in cases.iter().enumerate() {
        let mut q = vec![0.0; n];
        let mut v = vec![0.0; n];
        let mut a = vec![0.0; n];
        for (p, &i) in idx.iter().enumerate() {
            q[i] = vector(&c["q"])[p];
            v[i] = vector(&c["v"])[p];
            a[i] = vector(&c["a"])[p];
        }
        let poses = m.forward(&base(), &q);
        let grip = m.frame_pose(&poses, frame);
        let t = vector(&c["grip_translation"]);
        assert!(
            (grip.translation.vector - Vector3::new(t[0], t[1], t[2])).norm() < 1e-9,
            "case {k}: grip position"
        );
        let r = matrix(&c["grip_rotation"]);
        let ours = grip.rotation.to_rotation_matrix();
        assert!(
            (DMatrix::from_column_slice(3, 3, ours.matrix().as_slice()) - &r)
                .abs()
                .max()
                < 1e-9,
            "case {k}: grip rotation"
        );

        let reorder = |mat: &DMatrix<f64>| {
            DMatrix::from_fn(mat.nrows(), n, |row, col| {
                mat[(row, idx.iter().position(|&i| i == col).unwrap())]
            })
        };
        let jac = m.frame_jacobian(&poses, frame);
        let jref = reorder(&matrix(&c["jacobian"]));
        assert!(
            (DMatrix::from_column_slice(6, n, jac.as_slice()) - &jref)
                .abs()
                .max()
                < 1e-9,
            "case {k}: jacobian"
        );

        let mref = matrix(&c["mass_matrix"]);
        let mref = DMatrix::from_fn(n, n, |r, s| {
            mref[(
                idx.iter().position(|&i| i == r).unwrap(),
                idx.iter().position(|&i| i == s).unwrap(),
            )]
        });
        let mm = m.mass_matrix(&poses);
        assert!(
            (&mm - &mref).abs().max() < 1e-9,
            "case {k}: mass matrix\n{mm}\n{mref}"
        );

        let per_joint = |key: &str| {
            let r = vector(&c[key]);
            let mut out = vec![0.0; n];
            for (p, &i) in idx.iter().enumerate() {
                out[i] = r[p];
            }
            out
        };
        let g = m.gravity_torques(&poses, &GRAVITY);
        let gref = per_joint("gravity");
        let rnea = m.inverse_dynamics(&poses, &v, &a, &GRAVITY);
        let rref = per_joint("rnea");
        for i in 0..n {
            assert!(
                (g[i] - gref[i]).abs() < 1e-9,
                "case {k}: gravity torque {i}: {} vs {}",
                g[i],
                gref[i]
            );
            assert!(
                (rnea[i] - rref[i]).abs() < 1e-8,
                "case {k}: rnea torque {i}: {} vs {}",
                rnea[i],
                rref[i]
            );
        }
    }
}

#[test]
fn jacobian_matches_finite_differences_of_forward_kinematics() {
    let m = sawyer();
    let frame = m.frame("grip_point").unwrap();
    let mut seed = 7u64;
    let mut rnd = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    for _ in 0..20 {
        let q: Vec<f64> = m
            .bodies
            .iter()
            .map(|b| {
                let (lo, hi) = (b.limits.lower.max(-3.0), b.limits.upper.min(3.0));
                lo + (hi - lo) * rnd()
            })
            .collect();
        let poses = m.forward(&base(), &q);
        let j = m.frame_jacobian(&poses, frame);
        let p0 = m.frame_pose(&poses, frame);
        let h = 1e-7;
        for i in 0..m.dof() {
            let mut qh = q.clone();
            qh[i] += h;
            let ph = m.frame_pose(&m.forward(&base(), &qh), frame);
            let dp = (ph.translation.vector - p0.translation.vector) / h;
            let dr = (ph.rotation * p0.rotation.inverse()).scaled_axis() / h;
            for r in 0..3 {
                assert!((j[(r, i)] - dp[r]).abs() < 1e-5, "linear row {r} col {i}");
                assert!(
                    (j[(r + 3, i)] - dr[r]).abs() < 1e-5,
                    "angular row {r} col {i}"
                );
            }
        }
        // M is symmetric positive definite.
        let mm = m.mass_matrix(&poses);
        assert!((&mm - mm.transpose()).abs().max() < 1e-12);
        assert!(mm.cholesky().is_some());
    }
}
