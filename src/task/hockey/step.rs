//! One control period of the air-hockey scene: the joint PD chain at every physics step,
//! faults, Rapier's step, the constraints counted, the serve's outcome, the camera's
//! observation; and the trace the plots are drawn from.

use super::{HockeyEnv, HockeyTrace};

impl HockeyEnv {
    /// Advances one control period.
    pub fn step(&mut self) {
        if self.fault.is_some() {
            return;
        }
        self.arm.begin_period();
        let dt = self.world.dt_s();
        for _ in 0..self.substeps {
            let mut s = match self.world.sound_robot_state(self.robot) {
                Ok(s) => s,
                Err(why) => {
                    self.fault = Some(crate::task::Fault::BlowUp(why.0));
                    return;
                }
            };
            let poses = self.arm.model.forward(&self.arm.base, &s.q);
            let measured = self
                .arm
                .model
                .frame_pose(&poses, &self.arm.mallet)
                .translation
                .vector;
            let reference = self.mallet_pose(self.arm.pd.reference().0);
            self.worst_tracking_m = self
                .worst_tracking_m
                .max((measured - reference).xy().norm());
            // The disc hangs vertically under the frame (the challenge's plugin keeps the mallet
            // vertical), at the puck's height: where the arm's motion takes the frame by the
            // step's end.
            let disc_at = self.disc.map(|_| {
                let v = self.arm.mallet_velocity(&s.q, &s.qd);
                nalgebra::Vector3::new(measured.x + v.x * dt, measured.y + v.y * dt, 0.01)
            });
            let poses = match self.faults.as_mut() {
                Some(f) if f.faults.joint_noise_rad > 0.0 => {
                    f.add_joint_noise(&mut s.q);
                    self.arm.model.forward(&self.arm.base, &s.q)
                }
                _ => poses,
            };
            let qd = self.arm.pd.filter_velocity(&s.qd);
            let bias = self
                .arm
                .model
                .bias_torques(&poses, &qd, &crate::robot::GRAVITY);
            let mut tau = self
                .arm
                .pd
                .torques(&self.arm.model, &poses, &s.q, &qd, &bias, dt);
            if let Some(f) = &self.faults {
                tau *= f.faults.torque_scale;
            }
            self.world.set_joint_torques(self.robot, tau.as_slice());
            if let (Some(disc), Some(at)) = (self.disc, disc_at) {
                self.world.move_kinematic(disc, &at);
            }
            self.world.step();
        }
        self.ticks += 1;
        self.fault = self.world.blow_up().map(crate::task::Fault::BlowUp);
        if self.fault.is_some() {
            return;
        }
        if self.faults.is_some() {
            self.observe();
        }
        self.check_constraints();
        self.referee();
        if self.trace.is_some() {
            self.record();
        }
    }

    /// Starts recording a trace for plots.
    pub fn record_trace(&mut self) {
        let q_limit = self
            .arm
            .model
            .bodies
            .iter()
            .map(|b| b.limits.upper)
            .collect();
        let qd_limit = self
            .arm
            .model
            .bodies
            .iter()
            .map(|b| b.limits.velocity)
            .collect();
        self.trace = Some(HockeyTrace {
            q_limit,
            qd_limit,
            ..HockeyTrace::default()
        });
        self.record();
    }

    /// The trace recorded so far.
    pub fn trace(&self) -> Option<&HockeyTrace> {
        self.trace.as_ref()
    }

    fn record(&mut self) {
        let t = self.world.time_s();
        let p = self.true_puck_position();
        let m = self.mallet_position();
        let r = self.arm.mallet_ref.0;
        let s = self.world.robot_state(self.robot);
        if let Some(tr) = self.trace.as_mut() {
            tr.t_s.push(t);
            tr.puck.push([p.x, p.y]);
            tr.mallet.push([m.x, m.y]);
            tr.mallet_ref.push([r.x, r.y]);
            tr.q.push(s.q);
            tr.qd.push(s.qd);
        }
    }
}
