//! Reading one observation: each mapped key's array, its length and finiteness, a pose from a
//! position and a quaternion in the stated order; and the errors that name the key.

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};

use super::map::{Observation, QuaternionOrder};

/// An observation arbor cannot use, naming its key.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ObservationError {
    /// A mapped key is not in the observation.
    #[error("the observation has no `{key}` ({what}); it has: {have}")]
    Missing {
        /// The key.
        key: String,
        /// What the scene maps it to.
        what: String,
        /// The keys it has.
        have: String,
    },
    /// A key's array has the wrong length.
    #[error("`{key}` ({what}) has {found} values; expected {expected}")]
    Length {
        /// The key.
        key: String,
        /// What the scene maps it to.
        what: String,
        /// Values expected.
        expected: usize,
        /// Values found.
        found: usize,
    },
    /// A value is NaN or infinite.
    #[error("`{key}` ({what}) holds a non-finite value")]
    NotFinite {
        /// The key.
        key: String,
        /// What the scene maps it to.
        what: String,
    },
    /// A quaternion that is not of unit length.
    #[error("`{key}` is not a unit quaternion (norm {norm:.4})")]
    NotUnit {
        /// The key.
        key: String,
        /// Its norm.
        norm: f64,
    },
    /// The reported tool pose disagrees with the forward kinematics of the reported joints.
    #[error(
        "the tool's reported pose (`{position}`, `{orientation}`) is {distance_mm:.1} mm and \
         {angle_deg:.1}° from the robot model's forward kinematics of the reported joints \
         (tolerance {tolerance_mm:.1} mm, {tolerance_deg:.1}°): check `outside.quaternion`, the \
         joints' order (robot.arm_joints), the units (m, rad), robot.base and robot.tool_frame"
    )]
    ToolMismatch {
        /// The position key.
        position: String,
        /// The orientation key.
        orientation: String,
        /// How far apart the positions are, mm.
        distance_mm: f64,
        /// How far apart the orientations are, degrees.
        angle_deg: f64,
        /// The tolerance, mm.
        tolerance_mm: f64,
        /// The tolerance, degrees.
        tolerance_deg: f64,
    },
}

/// The `n` values of key `key`, finite.
pub(super) fn array(
    obs: &Observation,
    key: &str,
    n: usize,
    what: &str,
) -> Result<Vec<f64>, ObservationError> {
    let v = obs.get(key).ok_or_else(|| {
        let mut have: Vec<&str> = obs.keys().map(String::as_str).collect();
        have.sort_unstable();
        ObservationError::Missing {
            key: key.to_owned(),
            what: what.to_owned(),
            have: have.join(", "),
        }
    })?;
    if v.len() != n {
        return Err(ObservationError::Length {
            key: key.to_owned(),
            what: what.to_owned(),
            expected: n,
            found: v.len(),
        });
    }
    if !v.iter().all(|x| x.is_finite()) {
        return Err(ObservationError::NotFinite {
            key: key.to_owned(),
            what: what.to_owned(),
        });
    }
    Ok(v.clone())
}

/// The pose at keys `position` and `orientation`; the quaternion must be of unit length (to
/// 1 %), then is normalised.
pub(super) fn pose(
    obs: &Observation,
    position: &str,
    orientation: &str,
    what: &str,
    order: QuaternionOrder,
) -> Result<Isometry3<f64>, ObservationError> {
    let p = array(obs, position, 3, &format!("{what}'s position"))?;
    let q = array(obs, orientation, 4, &format!("{what}'s orientation"))?;
    let q = match order {
        QuaternionOrder::Wxyz => Quaternion::new(q[0], q[1], q[2], q[3]),
        QuaternionOrder::Xyzw => Quaternion::new(q[3], q[0], q[1], q[2]),
    };
    let norm = q.norm();
    if (norm - 1.0).abs() > 0.01 {
        return Err(ObservationError::NotUnit {
            key: orientation.to_owned(),
            norm,
        });
    }
    Ok(Isometry3::from_parts(
        Translation3::new(p[0], p[1], p[2]),
        UnitQuaternion::from_quaternion(q),
    ))
}
