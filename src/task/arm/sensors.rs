//! The arm world's sensors: [`ArmView`] for the Rapier world — the encoders' forward
//! kinematics, the fingers and their collision shapes, the scene file's sizes and regions, the
//! camera through the scene's faults, and the estimate — and `observe`, the perception chain's
//! step after each control period (the faults' observer, the gripper's object detection, the
//! estimate).

use nalgebra::{Isometry3, Vector3};

use super::view::region_target;
use super::{ArmCommand, ArmEnv, ArmView, Region};

impl ArmView for ArmEnv {
    fn now(&self) -> f64 {
        self.world.time_s()
    }

    fn control_dt_s(&self) -> f64 {
        ArmEnv::control_dt_s(self)
    }

    fn tool_pose(&self) -> Isometry3<f64> {
        self.kinematics().tool
    }

    fn closing_axis(&self) -> Vector3<f64> {
        self.closing_in_tool
    }

    fn fingers(&self) -> Vec<f64> {
        self.kinematics().fingers.clone()
    }

    fn finger_speeds(&self) -> Vec<f64> {
        let s = self.world.robot_state(self.robot);
        self.gripper.fingers().iter().map(|&i| s.qd[i]).collect()
    }

    fn open_gap(&self) -> f64 {
        self.hand.open_gap_m
    }

    fn pad_half_width(&self) -> f64 {
        self.hand.finger_half_width_m
    }

    fn fingers_z(&self) -> [f64; 2] {
        self.hand_geometry().fingers_z(self.kinematics())
    }

    fn pad_positions(&self) -> [f64; 2] {
        self.hand_geometry().pad_positions(self.kinematics())
    }

    fn arm_joints(&self) -> (Vec<f64>, Vec<f64>) {
        let s = self.world.robot_state(self.robot);
        let arm = self.osc.joints();
        (
            arm.iter().map(|&i| s.q[i]).collect(),
            arm.iter().map(|&i| s.qd[i]).collect(),
        )
    }

    fn gripper_closed_for(&self) -> u64 {
        self.closed_for
    }

    fn object_half(&self, name: &str) -> Option<[f64; 3]> {
        (self.sizes.get(name).copied())
            .or_else(|| Some(region_target(&self.region(name)?, self.table_top_z).1))
    }

    fn object_names(&self) -> Vec<String> {
        let mut v = self.movable.clone();
        v.sort();
        v
    }

    fn region(&self, name: &str) -> Option<Region> {
        self.regions
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, r)| *r)
    }

    fn table_top_z(&self) -> f64 {
        self.table_top_z
    }

    fn sighting(&self, name: &str) -> Option<(Isometry3<f64>, Isometry3<f64>)> {
        if let Some(f) = &self.faults
            && f.faults.perturbs_observations()
            && let Some(i) = self.movable.iter().position(|n| n == name)
            && let Some(p) = f.observed.get(i)
        {
            let then = f.observed.get(self.movable.len()).copied();
            return Some((*p, then.unwrap_or_else(|| self.kinematics().tool)));
        }
        let pose = match self.objects.get(name) {
            Some(id) => self.world.object_pose(*id),
            None => region_target(&self.region(name)?, self.table_top_z).0,
        };
        Some((pose, self.kinematics().tool))
    }

    fn observation_noise_m(&self) -> f64 {
        self.faults.as_ref().map_or(0.0, |f| f.faults.obs_noise_m)
    }

    fn holding(&self, name: &str) -> bool {
        self.movable
            .iter()
            .position(|n| n == name)
            .is_some_and(|k| self.held.get(k).copied().unwrap_or(false))
    }

    fn observation_noise_rad(&self) -> f64 {
        self.faults.as_ref().map_or(0.0, |f| f.faults.obs_noise_rad)
    }

    fn estimated_position(&self, name: &str) -> Option<Vector3<f64>> {
        if self.observation_noise_m() > 0.0
            && let Some(k) = self.movable.iter().position(|n| n == name)
            && let Some(p) = self.estimates.get(k)
        {
            return Some(p);
        }
        self.object_position(name)
    }

    fn command(&self) -> ArmCommand {
        self.command
    }

    fn set_command(&mut self, c: ArmCommand) {
        self.command = c;
    }

    fn osc_max_step(&self) -> f64 {
        self.osc.gains().max_step_m
    }

    fn max_yaw_step(&self) -> f64 {
        self.osc.gains().max_yaw_rate * ArmEnv::control_dt_s(self)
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
        ArmEnv::align_fingers_with(self, name);
    }

    fn count_refused_action(&mut self) {
        self.actions_refused += 1;
    }

    fn refused_actions(&self) -> u64 {
        self.actions_refused
    }

    fn finger_yaw_to(&self, name: &str, goal: bool) -> f64 {
        ArmEnv::finger_yaw_to(self, name, goal)
    }

    fn finger_misalignment(&self, name: &str) -> f64 {
        ArmEnv::finger_misalignment(self, name)
    }
}

impl ArmEnv {
    /// The encoders as a robot driver publishes them: the arm's joints, then the fingers', as
    /// model joint indices with their positions and velocities.
    pub fn encoder_state(&self) -> (Vec<usize>, Vec<f64>, Vec<f64>) {
        let s = self.world.robot_state(self.robot);
        let joints: Vec<usize> = (self.osc.joints().iter())
            .chain(self.gripper.fingers())
            .copied()
            .collect();
        let q = joints.iter().map(|&i| s.q[i]).collect();
        let qd = joints.iter().map(|&i| s.qd[i]).collect();
        (joints, q, qd)
    }

    /// Every movable object's true pose, world frame (what a served arm publishes on `/tf`).
    pub fn true_object_poses(&self) -> Vec<(String, Isometry3<f64>)> {
        let truth = self.truth();
        (self.movable.iter())
            .filter_map(|n| Some((n.clone(), truth.pose(n)?)))
            .collect()
    }

    /// Physics steps whose torques from outside were missing or unusable.
    pub fn torques_refused(&self) -> u64 {
        self.torques_refused
    }

    /// The robot's base in the world.
    pub fn base_pose(&self) -> Isometry3<f64> {
        self.base
    }

    /// Commands the coming period as a task-space driver takes it (robosuite's OSC_POSE delta,
    /// MoveIt Servo's twist over one period): the grip point's displacement `d` (m) and the
    /// tool's turn (axis-angle, rad), world frame, and the gripper (`grip` > 0 closes). The
    /// displacement is a fraction of the OSC's step, as a leaf's; the turn's part about the
    /// vertical turns the yaw goal (this arm's OSC keeps the start tilt, as its leaves do).
    pub fn command_displacement(&mut self, d: &Vector3<f64>, turn: &Vector3<f64>, grip: f64) {
        let step = self.osc.gains().max_step_m;
        let delta = [d.x / step, d.y / step, d.z / step];
        self.set_command(ArmCommand { delta, grip });
        let tool = self.kinematics().tool.rotation;
        let goal = nalgebra::UnitQuaternion::from_scaled_axis(*turn) * tool;
        let (_, _, yaw) = (goal * self.osc.start_rotation().inverse()).euler_angles();
        // Continued from the yaw now asked for, so a turn past ±π does not wrap back.
        let now = self.osc.yaw();
        let wrapped = now + (yaw - now + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
            - std::f64::consts::PI;
        self.osc.set_yaw(wrapped);
    }

    /// After each control period: hands the true poses of the movable objects to the faults'
    /// observer with the tool's pose of the same moment after them (the encoders', kept with
    /// the camera frame of its time stamp), updates the gripper's object detection, and takes
    /// the observations into the estimate: the perception chain's last links.
    pub(super) fn observe(&mut self) {
        if self.faults.is_some() {
            let truth = self.truth();
            let mut truth: Vec<Isometry3<f64>> =
                self.movable.iter().filter_map(|n| truth.pose(n)).collect();
            let n = truth.len();
            truth.push(self.kinematics().tool);
            if let Some(f) = self.faults.as_mut() {
                f.observe(truth, n);
            }
        }
        let closing = self.closed_for > 0;
        let held = super::hand::detect_held(self, &self.movable, &self.held, closing);
        self.held = held;
        let noise = self.observation_noise_m();
        if noise > 0.0 {
            let dt = ArmEnv::control_dt_s(self);
            let alpha = dt / (super::super::estimate::SMOOTHING_S + dt);
            let hand = self.kinematics().tool;
            let seen: Vec<_> = (self.movable.iter())
                .map(|name| (self.object_position(name), self.holding(name)))
                .collect();
            for (k, (p, held)) in seen.into_iter().enumerate() {
                if let Some(p) = p {
                    self.estimates
                        .update(k, p, held.then_some(&hand), alpha, noise);
                }
            }
        }
    }
}
