//! A world arbor does not simulate hands arbor one observation each control period: named
//! arrays of numbers ([`Observation`]). What each key means is the scene file's `outside:`
//! section, one per scene kind (`arm::outside`, `hockey::outside`); reading a key checks it is
//! there, of the right length and finite, and an error names the key and what it was mapped to.

use std::collections::HashMap;

/// One observation of a world from outside: each key's values, as the world names them.
pub type Observation = HashMap<String, Vec<f64>>;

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
    /// A position that cannot be where the scene says the world is: the frame mapping is wrong.
    #[error(
        "`{key}` ({what}) puts it at ({x:.3}, {y:.3}) m in the scene's frame, outside {bound}: \
         check `outside.frame_origin` and the indices"
    )]
    OffTable {
        /// The key.
        key: String,
        /// What the scene maps it to.
        what: String,
        /// The position in the scene's frame.
        x: f64,
        /// Its y.
        y: f64,
        /// The region it should be in.
        bound: String,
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
pub(crate) fn array(
    obs: &Observation,
    key: &str,
    n: usize,
    what: &str,
) -> Result<Vec<f64>, ObservationError> {
    let v = obs.get(key).ok_or_else(|| missing(obs, key, what))?;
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

/// Values `index` of key `key`'s array, finite.
pub(crate) fn pick(
    obs: &Observation,
    key: &str,
    index: &[usize],
    what: &str,
) -> Result<Vec<f64>, ObservationError> {
    let v = obs.get(key).ok_or_else(|| missing(obs, key, what))?;
    let need = index.iter().max().map_or(0, |m| m + 1);
    if v.len() < need {
        return Err(ObservationError::Length {
            key: key.to_owned(),
            what: format!("{what}, at indices {index:?}"),
            expected: need,
            found: v.len(),
        });
    }
    let out: Vec<f64> = index.iter().map(|&i| v[i]).collect();
    if !out.iter().all(|x| x.is_finite()) {
        return Err(ObservationError::NotFinite {
            key: key.to_owned(),
            what: what.to_owned(),
        });
    }
    Ok(out)
}

fn missing(obs: &Observation, key: &str, what: &str) -> ObservationError {
    let mut have: Vec<&str> = obs.keys().map(String::as_str).collect();
    have.sort_unstable();
    ObservationError::Missing {
        key: key.to_owned(),
        what: what.to_owned(),
        have: have.join(", "),
    }
}
