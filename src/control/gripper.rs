//! A parallel gripper driven by a sign: close squeezes with a constant, limited force (so it holds
//! by friction, never by position servoing into the object); open drives the fingers back to
//! their open stop under a force-limited PD.

use super::ControlError;
use crate::robot::Model;

/// Gripper gains.
#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GripperGains {
    /// Squeeze force of each finger when closing, N. Default 10 (the reference's fingers reach 20).
    pub squeeze_n: f64,
    /// Opening stiffness, N/m. Default 2000.
    pub kp_open: f64,
    /// Force limit of each finger, N. Default 20.
    pub max_force_n: f64,
}

impl Default for GripperGains {
    fn default() -> Self {
        GripperGains {
            squeeze_n: 10.0,
            kp_open: 2000.0,
            max_force_n: 20.0,
        }
    }
}

impl GripperGains {
    /// Checks the forces and the stiffness: none negative, the force limit above zero.
    pub fn check(&self, c: &mut crate::util::Checker) {
        c.non_negative("squeeze_n", self.squeeze_n);
        c.non_negative("kp_open", self.kp_open);
        c.positive("max_force_n", self.max_force_n);
        if self.max_force_n > 0.0 && self.squeeze_n > self.max_force_n {
            c.fail(
                "squeeze_n",
                format!(
                    "{} N is more than the fingers' force limit, max_force_n ({} N), which would \
                     cut it",
                    self.squeeze_n, self.max_force_n
                ),
            );
        }
    }
}

/// The gripper controller for a set of finger joints whose positive direction closes.
#[derive(Clone, Debug)]
pub struct Gripper {
    gains: GripperGains,
    fingers: Vec<usize>,
    command: f64,
}

impl Gripper {
    /// A controller of the finger joints named.
    pub fn new(
        model: &Model,
        fingers: &[&str],
        gains: GripperGains,
    ) -> Result<Gripper, ControlError> {
        let fingers = fingers
            .iter()
            .map(|j| {
                model.joint_index(j).ok_or_else(|| ControlError::Missing {
                    robot: model.name.clone(),
                    what: "joint",
                    name: (*j).to_owned(),
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Gripper {
            gains,
            fingers,
            command: -1.0,
        })
    }

    /// Sets the command: a positive number closes, anything else opens (seed 001's sign).
    pub fn set_command(&mut self, sign: f64) {
        self.command = if sign > 0.0 { 1.0 } else { -1.0 };
    }

    /// The command: +1 closing, −1 opening.
    pub fn command(&self) -> f64 {
        self.command
    }

    /// The finger joints.
    pub fn fingers(&self) -> &[usize] {
        &self.fingers
    }

    /// Adds the finger forces for joint positions `q` to `tau`.
    pub fn add_torques(&self, q: &[f64], tau: &mut [f64]) {
        let g = &self.gains;
        for &i in &self.fingers {
            let f = if self.command > 0.0 {
                g.squeeze_n
            } else {
                -g.kp_open * q[i]
            };
            tau[i] += f.clamp(-g.max_force_n, g.max_force_n);
        }
    }
}
