//! Reading a pose from one observation: a position and a quaternion in the stated order.

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};

use super::map::QuaternionOrder;
use crate::task::observed::{Observation, ObservationError, array};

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
