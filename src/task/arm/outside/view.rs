//! [`ArmView`] of a world from outside: the encoders' forward kinematics of the observed joints,
//! the observed objects, the scene file's knowledge, and the command the leaves set.

use nalgebra::{Isometry3, Vector3};

use super::ObservedArm;
use crate::task::arm::{ArmCommand, ArmView, Region};

impl ArmView for ObservedArm {
    fn now(&self) -> f64 {
        self.ticks as f64 * self.know.control_dt_s
    }

    fn control_dt_s(&self) -> f64 {
        self.know.control_dt_s
    }

    fn tool_pose(&self) -> Isometry3<f64> {
        self.kinematics.tool
    }

    fn closing_axis(&self) -> Vector3<f64> {
        self.know.closing_in_tool
    }

    fn fingers(&self) -> Vec<f64> {
        self.kinematics.fingers.clone()
    }

    fn finger_speeds(&self) -> Vec<f64> {
        self.know.fingers.iter().map(|&i| self.qd[i]).collect()
    }

    fn open_gap(&self) -> f64 {
        self.know.hand.open_gap_m
    }

    fn pad_positions(&self) -> [f64; 2] {
        self.geometry().pad_positions(&self.kinematics)
    }

    fn pad_half_width(&self) -> f64 {
        self.know.hand.finger_half_width_m
    }

    fn fingers_z(&self) -> [f64; 2] {
        self.geometry().fingers_z(&self.kinematics)
    }

    fn gripper_closed_for(&self) -> u64 {
        self.closed_for
    }

    fn arm_joints(&self) -> (Vec<f64>, Vec<f64>) {
        (
            self.know
                .arm
                .iter()
                .map(|&i| self.kinematics.q[i])
                .collect(),
            self.know.arm.iter().map(|&i| self.qd[i]).collect(),
        )
    }

    fn object_half(&self, name: &str) -> Option<[f64; 3]> {
        (self.know.sizes.get(name).copied()).or_else(|| {
            Some(
                crate::task::arm::view::region_target(&self.region(name)?, self.know.table_top_z).1,
            )
        })
    }

    fn object_names(&self) -> Vec<String> {
        let mut v = self.know.movable.clone();
        v.sort();
        v
    }

    fn region(&self, name: &str) -> Option<Region> {
        (self.know.regions.iter())
            .find(|(n, _)| n == name)
            .map(|(_, r)| *r)
    }

    fn table_top_z(&self) -> f64 {
        self.know.table_top_z
    }

    fn sighting(&self, name: &str) -> Option<(Isometry3<f64>, Isometry3<f64>)> {
        let p = self.objects.get(name).copied().or_else(|| {
            (self.know.fixtures.iter())
                .find(|(n, _)| n == name)
                .map(|(_, p)| *p)
        });
        let p = match p {
            Some(p) => p,
            None => {
                crate::task::arm::view::region_target(&self.region(name)?, self.know.table_top_z).0
            }
        };
        Some((p, self.kinematics.tool))
    }

    fn observation_noise_m(&self) -> f64 {
        0.0
    }

    fn observation_noise_rad(&self) -> f64 {
        0.0
    }

    fn estimated_position(&self, name: &str) -> Option<Vector3<f64>> {
        self.object_position(name)
    }

    fn holding(&self, name: &str) -> bool {
        (self.know.movable.iter())
            .position(|n| n == name)
            .is_some_and(|k| self.held.get(k).copied().unwrap_or(false))
    }

    fn command(&self) -> ArmCommand {
        self.command
    }

    fn set_command(&mut self, c: ArmCommand) {
        self.command = c;
    }

    fn osc_max_step(&self) -> f64 {
        self.know.gains.max_step_m
    }

    fn max_yaw_step(&self) -> f64 {
        self.know.gains.max_yaw_rate * self.know.control_dt_s
    }

    fn yaw_goal(&self) -> f64 {
        self.osc.yaw()
    }

    fn yaw_goal_now(&self) -> f64 {
        self.osc.yaw_now()
    }

    fn set_yaw_goal(&mut self, yaw: f64) {
        self.osc.set_yaw(yaw);
    }

    fn align_fingers_with(&mut self, name: &str) {
        let others = self.named();
        let turn = self.geometry().align_turn(
            self,
            &self.kinematics,
            &self.osc.goal_rotation(),
            name,
            &others,
        );
        if let Some(turn) = turn {
            let yaw = self.osc.yaw() + turn;
            self.osc.set_yaw(yaw);
        }
    }

    fn finger_yaw_to(&self, name: &str, goal: bool) -> f64 {
        let from = if goal {
            self.osc.goal_rotation()
        } else {
            self.kinematics.tool.rotation
        };
        self.geometry()
            .face_yaw_error(self, name, &from)
            .unwrap_or(0.0)
    }

    fn finger_misalignment(&self, name: &str) -> f64 {
        let tool = self.kinematics.tool.rotation;
        (self.geometry().face_yaw_error(self, name, &tool)).map_or(f64::INFINITY, f64::abs)
    }

    fn count_refused_action(&mut self) {
        self.refused += 1;
    }

    fn refused_actions(&self) -> u64 {
        self.refused
    }
}
