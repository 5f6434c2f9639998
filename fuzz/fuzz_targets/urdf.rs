//! The URDF loader (`robot::parse_urdf`); a robot that loads is then used as a scene uses it:
//! forward kinematics, each frame's pose and Jacobian, the mass matrix and gravity torques at
//! the zero posture.
#![no_main]

// Links the allocation limit in.
extern crate arbor_fuzz;

use arbor::robot::parse_urdf;
use libfuzzer_sys::fuzz_target;
use nalgebra::{Isometry3, Vector3};

fuzz_target!(|data: &[u8]| {
    let Ok(src) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(model) = parse_urdf(std::path::Path::new("fuzz.urdf"), src) else {
        return;
    };
    let q = vec![0.0; model.dof()];
    let poses = model.forward(&Isometry3::identity(), &q);
    for f in &model.frames {
        let _ = model.frame_pose(&poses, f);
        let _ = model.frame_jacobian(&poses, f);
    }
    let _ = model.mass_matrix(&poses);
    let _ = model.gravity_torques(&poses, &Vector3::new(0.0, 0.0, -9.81));
});
