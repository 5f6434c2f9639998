//! One control period of the arm world: the command through the faults (a lost one leaves the
//! last in place), the OSC and the gripper at every physics step on the encoders' joint state,
//! torque faults, Rapier's step, the blow-up check, then the camera's observation and the trace.

use super::{ArmEnv, ArmView};

/// The arm's joint torques from outside, per physics step: (time, positions, velocities) to
/// torques (see [`ArmEnv::step_driven`]).
pub type Drive<'a> = dyn FnMut(f64, &[f64], &[f64]) -> Option<Vec<f64>> + 'a;

/// How far below the table's top an object's centre is off the table, m: nothing resting on
/// it, in a bin on it or held over it gets there.
const FALLEN_BELOW_TOP_M: f64 = 0.1;

impl ArmEnv {
    /// Takes every movable object that fell off the table out of play: held where it is, and
    /// remembered for the referee. Left to fall, it would reach 100 m/s after 10 s and read as
    /// a numerical blow-up, which it is not; an episode whose objects stay on the table is
    /// untouched by this, bit for bit.
    fn take_out_fallen(&mut self) {
        let low = self.table_top_z - FALLEN_BELOW_TOP_M;
        for name in &self.movable {
            let Some(&id) = self.objects.get(name) else {
                continue;
            };
            let z = self.world.object_pose(id).translation.z;
            if z < low && !self.fallen.iter().any(|(n, _)| n == name) {
                self.world.freeze_object(id);
                self.fallen.push((name.clone(), self.world.time_s()));
            }
        }
    }

    /// Advances one control period under the current command.
    pub fn step(&mut self) {
        self.step_driven(None);
    }

    /// [`ArmEnv::step`], the arm's joint torques at each physics step given from outside (a
    /// ROS 2 effort controller's command) instead of the OSC's: `drive` is called with the
    /// step's time and the encoders (arm then fingers, as [`ArmEnv::encoder_state`] orders
    /// them) and gives the arm's torques, N m, in its joints' order. `None`, or a wrong or
    /// non-finite answer, leaves the arm only its gravity and Coriolis compensation for that
    /// step, and is counted. The fingers stay the gripper's, from the command's grip.
    pub fn step_driven(&mut self, mut drive: Option<&mut Drive<'_>>) {
        if self.fault.is_some() {
            return;
        }
        if self.faults.as_ref().is_some_and(|f| f.drop_now) {
            // This period's command is lost: the controllers act on the last one.
            self.command = self.applied;
        }
        let c = self.command;
        self.applied = c;
        if !c.delta.iter().chain([&c.grip]).all(|x| x.is_finite()) {
            self.fault = Some(crate::task::Fault::Command(format!(
                "non-finite command {:?} at t = {:.3} s",
                c,
                self.now()
            )));
            return;
        }
        let grip = self.grip_position();
        self.forget_kinematics();
        let delta = self.command.delta;
        self.osc.set_delta(&grip, &delta);
        self.gripper.set_command(self.command.grip);
        self.closed_for = if self.command.grip > 0.0 {
            self.closed_for + 1
        } else {
            0
        };
        for _ in 0..self.substeps {
            self.osc.advance(self.world.dt_s());
            let mut s = match self.world.sound_robot_state(self.robot) {
                Ok(s) => s,
                Err(why) => {
                    self.fault = Some(crate::task::Fault::BlowUp(why.0));
                    break;
                }
            };
            if let Some(f) = self.faults.as_mut() {
                // Encoder noise on the arm's joints (the fingers are prismatic, read apart).
                let mut q: Vec<f64> = self.osc.joints().iter().map(|&i| s.q[i]).collect();
                f.add_joint_noise(&mut q);
                for (k, &i) in self.osc.joints().iter().enumerate() {
                    s.q[i] = q[k];
                }
            }
            let poses = self.model.forward(&self.base, &s.q);
            // One Newton–Euler pass serves the OSC and the fingers' compensation.
            let bias = self
                .model
                .bias_torques(&poses, &s.qd, &crate::robot::GRAVITY);
            let mut tau = match drive.as_mut() {
                None => self.osc.torques(&self.model, &poses, &s.q, &s.qd, &bias),
                Some(d) => {
                    let arm = self.osc.joints().to_vec();
                    let joints: Vec<usize> =
                        arm.iter().chain(self.gripper.fingers()).copied().collect();
                    let q: Vec<f64> = joints.iter().map(|&i| s.q[i]).collect();
                    let qd: Vec<f64> = joints.iter().map(|&i| s.qd[i]).collect();
                    let mut tau: Vec<f64> = bias.iter().copied().collect();
                    match d(self.world.time_s(), &q, &qd) {
                        Some(t) if t.len() == arm.len() && t.iter().all(|x| x.is_finite()) => {
                            for (k, &i) in arm.iter().enumerate() {
                                tau[i] = t[k];
                            }
                        }
                        _ => self.torques_refused += 1,
                    }
                    tau
                }
            };
            // Finger joints: Coriolis and gravity compensation of the fingers plus the squeeze.
            for &f in self.gripper.fingers() {
                tau[f] = bias[f];
            }
            self.gripper.add_torques(&s.q, &mut tau);
            if let Some(f) = &self.faults {
                for t in tau.iter_mut() {
                    *t *= f.faults.torque_scale;
                }
            }
            self.world.set_joint_torques(self.robot, &tau);
            self.world.step();
        }
        self.ticks += 1;
        self.take_out_fallen();
        if self.fault.is_none() {
            self.fault = self.world.blow_up().map(crate::task::Fault::BlowUp);
        }
        self.observe();
        if self.trace.is_some() {
            self.record();
        }
    }
}
