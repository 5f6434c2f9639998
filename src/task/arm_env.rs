//! An arm in a world under OSC and a gripper, stepped one control period at a time: the command
//! is seed 001's action, (dx, dy, dz) in [−1, 1] scaled to the OSC's maximum step plus a gripper
//! sign, set once a control period; torques are recomputed at every physics step.

use std::collections::HashMap;
use std::sync::Arc;

use nalgebra::{Isometry3, UnitQuaternion, Vector3};

use crate::control::{Gripper, Osc};
use crate::robot::Model;
use crate::sim::{ObjectId, RobotId, World};

/// One control period's command.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmCommand {
    /// Displacement of the grip point, each in [−1, 1] of the maximum step.
    pub delta: [f64; 3],
    /// Gripper sign: positive closes, otherwise opens.
    pub grip: f64,
}

/// An arm scene: world, robot, controllers and named objects.
pub struct ArmEnv {
    pub(crate) world: World,
    pub(crate) model: Arc<Model>,
    pub(crate) robot: RobotId,
    pub(crate) base: Isometry3<f64>,
    pub(crate) osc: Osc,
    pub(crate) gripper: Gripper,
    /// Every named body a leaf may refer to: the movable objects and the fixtures.
    pub(crate) objects: HashMap<String, ObjectId>,
    /// Half extents of each (a shape's bounding box).
    pub(crate) sizes: HashMap<String, [f64; 3]>,
    /// The movable objects, in placement order.
    pub(crate) movable: Vec<String>,
    /// Regions for goals.
    pub(crate) regions: Vec<(String, Region)>,
    /// The hand's geometry.
    pub(crate) hand: Hand,
    /// The fingers' closing axis in the tool frame.
    pub(crate) closing_in_tool: Vector3<f64>,
    /// The object the trace follows.
    pub(crate) focus: String,
    /// What counts as success, its object names resolved.
    pub(crate) goal: super::Goal,
    /// Longest episode, control periods.
    pub(crate) horizon: u64,
    pub(crate) substeps: usize,
    pub(crate) command: ArmCommand,
    /// Control periods stepped.
    pub(crate) ticks: u64,
    /// Consecutive control periods with a closing gripper command.
    pub(crate) closed_for: u64,
    /// Learned actions the policy guard refused.
    pub(crate) actions_refused: u64,
    pub(crate) table_top_z: f64,
    /// Grip-point path and goals, if recording.
    pub(crate) trace: Option<Trace>,
    /// The forward kinematics of the current physics state, computed on first use after a
    /// step: every leaf and observation of a tick reads the same.
    pub(crate) kinematics: std::sync::OnceLock<Kinematics>,
    /// Why the simulation can no longer be trusted (a blow-up, a non-finite command), once it
    /// happened: the world is stepped no further.
    pub(crate) fault: Option<super::Fault>,
    /// The scene's faults, if any is on.
    pub(crate) faults: Option<super::FaultState>,
    /// The object positions a learned leaf observes under a noisy camera.
    pub(crate) estimates: super::estimate::PositionEstimates,
    /// The command the controllers last acted on (what a lost command leaves in place).
    pub(crate) applied: ArmCommand,
    /// The referee is looking: poses are the truth, not what the leaves observe.
    pub(crate) judging: bool,
}

/// A box-shaped region of the world: centre and half extents, m.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Region {
    /// Centre, world frame.
    pub centre: Vector3<f64>,
    /// Half extents.
    pub half: Vector3<f64>,
}

/// The geometry of a parallel gripper that leaves and plots need beyond the URDF's joints.
#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Hand {
    /// Gap between the pads with the fingers open (finger joints at 0), m; each finger joint
    /// closes it by its own travel.
    pub open_gap_m: f64,
    /// The frame whose `closing_axis` the fingers close along (empty: the tool frame).
    pub closing_frame: String,
    /// The closing axis in that frame.
    pub closing_axis: [f64; 3],
    /// Distances from the grip point along the closing axis at which the open fingers are
    /// sampled when checking their clearance from other objects, m.
    pub finger_samples_m: Vec<f64>,
    /// Half the width of a finger across the closing axis, m.
    pub finger_half_width_m: f64,
}

impl Hand {
    /// Checks the geometry.
    pub fn check(&self, c: &mut crate::util::Checker) {
        c.positive("open_gap_m", self.open_gap_m);
        if c.finite_all("closing_axis", &self.closing_axis)
            && Vector3::from(self.closing_axis).norm() < 1e-9
        {
            c.fail("closing_axis", "the zero vector is not an axis");
        }
        c.non_negative_all("finger_samples_m", &self.finger_samples_m);
        c.non_negative("finger_half_width_m", self.finger_half_width_m);
    }
}

/// The arm's joints, body poses, tool pose and finger joints for one physics state.
#[derive(Debug)]
pub(crate) struct Kinematics {
    q: Vec<f64>,
    poses: crate::robot::Poses,
    tool: Isometry3<f64>,
    fingers: Vec<f64>,
}

/// What an episode's plots are drawn from, one entry a control period.
#[derive(Clone, Debug, Default)]
pub struct Trace {
    /// Simulated time, s.
    pub t_s: Vec<f64>,
    /// Grip point, world frame.
    pub grip: Vec<[f64; 3]>,
    /// OSC goal.
    pub goal: Vec<[f64; 3]>,
    /// Finger gap between the pads, m.
    pub gap: Vec<f64>,
    /// Each named object's centre, in name order.
    pub objects: Vec<Vec<[f64; 3]>>,
    /// Names of the objects in `objects`.
    pub names: Vec<String>,
    /// How far the fingers are from closing square to the focus object, degrees.
    pub misalign_deg: Vec<f64>,
    /// Joint positions.
    pub q: Vec<Vec<f64>>,
    /// Distance from the arm (every link but the fingers) and from each finger to the focus
    /// object, m.
    pub clearance: Vec<[f64; 3]>,
    /// Whether the scene's goal condition holds (its hold aside), each period.
    pub goal_holds: Vec<bool>,
    /// The goal condition as written, for the plot's legend (empty: the scene has none).
    pub goal_text: String,
}

impl ArmEnv {
    /// The control period, s.
    pub fn control_dt_s(&self) -> f64 {
        self.world.dt_s() * self.substeps as f64
    }

    /// Simulated time, s.
    pub fn now(&self) -> f64 {
        self.world.time_s()
    }

    /// Control periods stepped so far.
    pub fn ticks(&self) -> u64 {
        self.ticks
    }

    /// Sets the command for the next control period.
    pub fn set_command(&mut self, c: ArmCommand) {
        self.command = c;
    }

    /// The command last set.
    pub fn command(&self) -> ArmCommand {
        self.command
    }

    /// Keeps the gripper as it is and sets the motion.
    pub fn set_motion(&mut self, delta: [f64; 3]) {
        self.command.delta = delta;
    }

    /// Sets the gripper sign and keeps the motion.
    pub fn set_grip(&mut self, grip: f64) {
        self.command.grip = grip;
    }

    /// The grip point, world frame.
    pub fn grip_position(&self) -> Vector3<f64> {
        self.kinematics().tool.translation.vector
    }

    /// Forgets the cached grip point and fingers, as a physics step does (benches tick leaves
    /// without stepping, and must pay the forward kinematics every tick as a real tick does).
    #[doc(hidden)]
    pub fn forget_kinematics(&mut self) {
        self.kinematics = std::sync::OnceLock::new();
    }

    fn kinematics(&self) -> &Kinematics {
        self.kinematics.get_or_init(|| {
            let q = self.world.robot_state(self.robot).q;
            let poses = self.model.forward(&self.base, &q);
            let tool = self.model.frame_pose(&poses, self.osc.tool());
            let fingers = self.gripper.fingers().iter().map(|&i| q[i]).collect();
            Kinematics {
                q,
                poses,
                tool,
                fingers,
            }
        })
    }

    /// The displacement a full-scale motion command asks for, m.
    pub fn osc_max_step(&self) -> f64 {
        self.osc.gains().max_step_m
    }

    /// The yaw (rad, in [−π/4, π/4)) from the fingers' closing axis to the nearest face
    /// direction of the named object, for the tool orientation `tool`.
    fn face_yaw_error(&self, name: &str, tool: &UnitQuaternion<f64>) -> Option<f64> {
        let p = self.object_pose(name)?;
        let ax = p.rotation * Vector3::x();
        let face = ax.y.atan2(ax.x);
        let closing = tool * self.closing_in_tool;
        let now = closing.y.atan2(closing.x);
        let quarter = std::f64::consts::FRAC_PI_2;
        let d = (face - now).rem_euclid(quarter);
        Some(if d > quarter / 2.0 { d - quarter } else { d })
    }

    /// Turns the gripper about the vertical so its fingers close across a pair of faces of the
    /// named object. Of the four wrist yaws that do (two face pairs, each reachable turning either
    /// way), it takes the smallest turn that keeps the last wrist joint 0.3 rad inside its
    /// limits, preferring the face pair whose open fingers stay 1.5 cm clear of other objects
    /// (a neighbour along the closing axis gets knocked). Does nothing for an unknown object.
    pub fn align_fingers_with(&mut self, name: &str) {
        use std::f64::consts::{FRAC_PI_2, PI};
        let Some(d) = self.face_yaw_error(name, &self.osc.goal_rotation()) else {
            return;
        };
        let k = self.kinematics();
        let (q, poses, tool) = (&k.q, &k.poses, &k.tool);
        let goal_axis = self.osc.goal_rotation() * self.closing_in_tool;
        let axis = tool.rotation * self.closing_in_tool;
        let goal_yaw = goal_axis.y.atan2(goal_axis.x);
        // How far the tool lags its yaw goal now.
        let lag = {
            let l = (goal_yaw - axis.y.atan2(axis.x)).rem_euclid(2.0 * PI);
            if l > PI { l - 2.0 * PI } else { l }
        };
        // The wrist joint that turns the tool about the vertical, and which way.
        let wrist = self.osc.tool().body.filter(|&b| b < q.len());
        let wrist_limits = wrist.map(|b| {
            let j = &self.model.bodies[b];
            let up = (poses.bodies[b].rotation * j.axis).z;
            (b, j.limits.lower + 0.3, j.limits.upper - 0.3, up)
        });
        let other = if d < 0.0 {
            d + FRAC_PI_2
        } else {
            d - FRAC_PI_2
        };
        let (room_d, room_o) = (
            self.finger_room(name, goal_yaw + d),
            self.finger_room(name, goal_yaw + other),
        );
        let mut best: Option<((bool, bool, f64), f64)> = None;
        for (base, room, rival) in [(d, room_d, room_o), (other, room_o, room_d)] {
            for turn in [base, base + PI, base - PI] {
                let feasible = wrist_limits.is_none_or(|(b, lo, hi, up)| {
                    let q = q[b] + (turn + lag) / up;
                    up.abs() > 0.5 && (lo..=hi).contains(&q)
                });
                let roomy = room >= 0.015 || room >= rival;
                let key = (feasible, roomy, -turn.abs());
                if best.is_none_or(|(k, _)| key > k) {
                    best = Some((key, turn));
                }
            }
        }
        if let Some((_, turn)) = best {
            let yaw = self.osc.yaw() + turn;
            self.osc.set_yaw(yaw);
        }
    }

    /// The horizontal distance (m) from the open fingers, closing along `axis_yaw` around the
    /// named object's centre, to the footprint of every other object.
    fn finger_room(&self, name: &str, axis_yaw: f64) -> f64 {
        let Some(c) = self.object_position(name) else {
            return f64::INFINITY;
        };
        let (s, co) = axis_yaw.sin_cos();
        let mut room = f64::INFINITY;
        for (other, id) in &self.objects {
            if other == name {
                continue;
            }
            let p = self.world.object_pose(*id);
            let h = self.sizes[other];
            let inv = p.rotation.inverse();
            for side in [-1.0, 1.0] {
                for &r in &self.hand.finger_samples_m {
                    let f = Vector3::new(c.x + side * r * co, c.y + side * r * s, p.translation.z);
                    let l = inv * (f - p.translation.vector);
                    let dx = (l.x.abs() - h[0]).max(0.0);
                    let dy = (l.y.abs() - h[1]).max(0.0);
                    room = room.min((dx * dx + dy * dy).sqrt() - self.hand.finger_half_width_m);
                }
            }
        }
        room
    }

    /// The turn (rad, in [−π/4, π/4)) about the vertical that would now square the fingers to
    /// the named object's nearest faces, from the tool as it is or (`goal`) from the orientation
    /// the OSC was last asked for; 0 for an unknown object.
    pub fn finger_yaw_to(&self, name: &str, goal: bool) -> f64 {
        let from = if goal {
            self.osc.goal_rotation()
        } else {
            self.kinematics().tool.rotation
        };
        self.face_yaw_error(name, &from).unwrap_or(0.0)
    }

    /// The most the yaw goal turns in a control period, rad (the OSC's yaw-rate limit).
    pub fn max_yaw_step(&self) -> f64 {
        self.osc.gains().max_yaw_rate * self.control_dt_s()
    }

    /// How far (rad) the fingers now are from closing across a face of the named object.
    pub fn finger_misalignment(&self, name: &str) -> f64 {
        let tool = self.kinematics().tool.rotation;
        self.face_yaw_error(name, &tool)
            .map_or(f64::INFINITY, f64::abs)
    }

    /// The OSC's position goal.
    pub fn goal(&self) -> Vector3<f64> {
        self.osc.goal()
    }

    /// Half extents of a named object, m.
    pub fn object_half(&self, name: &str) -> Option<[f64; 3]> {
        self.sizes.get(name).copied()
    }

    /// A named object's pose as the leaves and policies observe it: the truth, unless the
    /// scene's faults add noise or latency (the referee always sees the truth). Under latency
    /// an object in the hand is estimated where the hand has taken it since its observation:
    /// it moves with the grip point, whose pose then and now the arm's encoders give. Without
    /// that a carried cube seems to trail the hand by the latency, and a descent that places it
    /// chases its own motion.
    pub fn object_pose(&self, name: &str) -> Option<Isometry3<f64>> {
        if let Some(f) = &self.faults
            && !self.judging
            && f.faults.perturbs_observations()
            && let Some(i) = self.movable.iter().position(|n| n == name)
            && let Some(p) = f.observed.get(i)
        {
            let hand_then = f.observed.get(self.movable.len());
            return Some(match hand_then {
                Some(then) if f.faults.latency_periods > 0 && self.holding(name) => {
                    self.kinematics().tool * then.inverse() * p
                }
                _ => *p,
            });
        }
        self.true_pose(name)
    }

    /// The standard deviation of the observed object positions, m (the sensor's specification:
    /// the scene's `faults.obs_noise_m`, 0 for an exact one).
    pub fn observation_noise_m(&self) -> f64 {
        self.faults.as_ref().map_or(0.0, |f| f.faults.obs_noise_m)
    }

    /// A named object's true pose.
    pub fn true_pose(&self, name: &str) -> Option<Isometry3<f64>> {
        self.objects.get(name).map(|id| self.world.object_pose(*id))
    }

    /// Hands this period's true poses of the movable objects to the faults' observer, and the
    /// grip point's pose of the same moment after them, unperturbed (the encoders' forward
    /// kinematics, kept with the camera frame of its time stamp for `object_pose`).
    pub(crate) fn observe(&mut self) {
        if self.faults.is_none() {
            return;
        }
        let mut truth: Vec<Isometry3<f64>> = self
            .movable
            .iter()
            .filter_map(|n| self.objects.get(n).map(|id| self.world.object_pose(*id)))
            .collect();
        let n = truth.len();
        truth.push(self.kinematics().tool);
        if let Some(f) = self.faults.as_mut() {
            f.observe(truth, n);
        }
        let noise = self.observation_noise_m();
        if noise > 0.0 {
            let dt = self.control_dt_s();
            let alpha = dt / (super::estimate::SMOOTHING_S + dt);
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

    /// A named object's position as a learned leaf observes it: under a noisy camera the
    /// scene's estimate (`task::estimate`: smoothed where the object holds still, in the world
    /// or in the hand), else `object_position`.
    pub fn estimated_position(&self, name: &str) -> Option<Vector3<f64>> {
        if self.observation_noise_m() > 0.0
            && !self.judging
            && let Some(k) = self.movable.iter().position(|n| n == name)
            && let Some(p) = self.estimates.get(k)
        {
            return Some(p);
        }
        self.object_position(name)
    }

    /// A named object's centre.
    pub fn object_position(&self, name: &str) -> Option<Vector3<f64>> {
        self.object_pose(name).map(|p| p.translation.vector)
    }

    /// Names of the movable objects, sorted.
    pub fn object_names(&self) -> Vec<String> {
        let mut v = self.movable.clone();
        v.sort();
        v
    }

    /// The named region of the scene.
    pub fn region(&self, name: &str) -> Option<Region> {
        self.regions
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, r)| *r)
    }

    /// True if the object's centre is inside the named region.
    pub fn in_region(&self, object: &str, region: &str) -> bool {
        match (self.object_position(object), self.region(region)) {
            (Some(p), Some(r)) => {
                let d = p - r.centre;
                (0..3).all(|i| d[i].abs() <= r.half[i])
            }
            _ => false,
        }
    }

    /// True if the object's centre is at least `height` above where it would rest on the table.
    pub fn lifted(&self, object: &str, height: f64) -> bool {
        match (self.object_position(object), self.object_half(object)) {
            (Some(p), Some(h)) => p.z > self.table_top_z + h[2] + height,
            _ => false,
        }
    }

    /// True if the object's own z axis is within `tolerance_rad` of the vertical.
    pub fn upright(&self, object: &str, tolerance_rad: f64) -> bool {
        self.object_pose(object).is_some_and(|p| {
            let z = p.rotation * Vector3::z();
            z.z.clamp(-1.0, 1.0).acos() <= tolerance_rad
        })
    }

    /// Height of the table top, m.
    pub fn table_top_z(&self) -> f64 {
        self.table_top_z
    }

    /// Finger joint positions, m (0 open).
    pub fn fingers(&self) -> Vec<f64> {
        self.kinematics().fingers.clone()
    }

    /// Gap between the pads with the fingers open, m (the hand's `open_gap_m`).
    pub fn open_gap(&self) -> f64 {
        self.hand.open_gap_m
    }

    /// Gap between the pads, m (the hand's `open_gap_m` when open).
    pub fn finger_gap(&self) -> f64 {
        self.hand.open_gap_m - self.fingers().iter().sum::<f64>()
    }

    /// Finger speeds, m/s (positive closing).
    pub fn finger_speeds(&self) -> Vec<f64> {
        let s = self.world.robot_state(self.robot);
        self.gripper.fingers().iter().map(|&i| s.qd[i]).collect()
    }

    /// Consecutive control periods the gripper has been commanded closed.
    pub fn gripper_closed_for(&self) -> u64 {
        self.closed_for
    }

    /// True if both fingers touch the named object.
    pub fn holding(&self, name: &str) -> bool {
        let Some(id) = self.objects.get(name) else {
            return false;
        };
        self.gripper
            .fingers()
            .iter()
            .all(|&f| self.world.link_touches(self.robot, f, *id))
    }

    /// True if two named objects touch.
    pub fn touching(&self, a: &str, b: &str) -> bool {
        match (self.objects.get(a), self.objects.get(b)) {
            (Some(x), Some(y)) => self.world.objects_touch(*x, *y),
            _ => false,
        }
    }

    /// True if `a` rests on `b`: touching it, centred over its top face and at the stacked height.
    pub fn on_top(&self, a: &str, b: &str) -> bool {
        let (Some(pa), Some(pb), Some(ha), Some(hb)) = (
            self.object_position(a),
            self.object_position(b),
            self.object_half(a),
            self.object_half(b),
        ) else {
            return false;
        };
        let dz = pa.z - pb.z - (ha[2] + hb[2]);
        let dxy = ((pa.x - pb.x).powi(2) + (pa.y - pb.y).powi(2)).sqrt();
        dz.abs() < 0.005 && dxy < hb[0] && self.touching(a, b)
    }

    /// Advances one control period under the current command.
    pub fn step(&mut self) {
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
            self.fault = Some(super::Fault::Command(format!(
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
                    self.fault = Some(super::Fault::BlowUp(why.0));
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
            let mut tau = self.osc.torques(&self.model, &poses, &s.q, &s.qd, &bias);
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
        if self.fault.is_none() {
            self.fault = self.world.blow_up().map(super::Fault::BlowUp);
        }
        if self.faults.is_some() {
            self.observe();
        }
        if self.trace.is_some() {
            self.record();
        }
    }

    /// Starts recording a trace for plots.
    pub fn record_trace(&mut self) {
        let names = self.object_names();
        self.trace = Some(Trace {
            objects: vec![Vec::new(); names.len()],
            names,
            goal_text: self
                .goal
                .condition
                .as_ref()
                .map(ToString::to_string)
                .unwrap_or_default(),
            ..Trace::default()
        });
        self.record();
    }

    /// The trace recorded so far.
    pub fn trace(&self) -> Option<&Trace> {
        self.trace.as_ref()
    }

    fn record(&mut self) {
        let t = self.world.time_s();
        let g = self.grip_position();
        let goal = self.osc.goal();
        let gap = self.finger_gap();
        let mis = self.finger_misalignment(&self.focus).to_degrees();
        let clear = match self.objects.get(&self.focus) {
            Some(id) => {
                let f = self.gripper.fingers();
                let others = (0..self.model.dof())
                    .filter(|b| !f.contains(b))
                    .map(|b| self.world.link_distance(self.robot, b, *id))
                    .fold(f64::INFINITY, f64::min);
                let finger = |k: usize| {
                    f.get(k)
                        .map_or(f64::NAN, |&b| self.world.link_distance(self.robot, b, *id))
                };
                [others, finger(0), finger(1)]
            }
            None => [f64::NAN; 3],
        };
        let names = self
            .trace
            .as_ref()
            .map(|tr| tr.names.clone())
            .unwrap_or_default();
        let hs: Vec<[f64; 3]> = names
            .iter()
            .map(|n| {
                self.true_pose(n)
                    .map(|p| p.translation.vector)
                    .map_or([f64::NAN; 3], |p| [p.x, p.y, p.z])
            })
            .collect();
        let holds = self.goal.condition.as_ref().is_some_and(|c| c.holds(self));
        if let Some(tr) = self.trace.as_mut() {
            tr.goal_holds.push(holds);
            tr.t_s.push(t);
            tr.grip.push([g.x, g.y, g.z]);
            tr.goal.push([goal.x, goal.y, goal.z]);
            tr.gap.push(gap);
            tr.misalign_deg.push(mis);
            tr.clearance.push(clear);
            tr.q.push(self.world.robot_state(self.robot).q);
            for (h, v) in tr.objects.iter_mut().zip(hs) {
                h.push(v);
            }
        }
    }
}

impl super::SceneView for ArmEnv {
    fn world(&self) -> &World {
        &self.world
    }

    fn robot(&self) -> RobotId {
        self.robot
    }

    fn target_and_actual(&self) -> (Vector3<f64>, Vector3<f64>) {
        (self.osc.goal(), self.grip_position())
    }

    fn command_values(&self) -> Vec<f64> {
        let g = self.osc.goal();
        let mut v = self.command.delta.to_vec();
        v.extend([self.command.grip, g.x, g.y, g.z]);
        v
    }
}

impl super::Scene for ArmEnv {
    type Config = super::ArmScene;
    type Trace = Trace;

    fn build(
        config: &super::ArmScene,
        model: Arc<Model>,
        seed: u64,
    ) -> Result<Self, super::TaskError> {
        config.build(model, seed)
    }

    fn time_s(&self) -> f64 {
        self.now()
    }

    fn control_ticks(&self) -> u64 {
        self.ticks
    }

    fn control_period_s(&self) -> f64 {
        self.control_dt_s()
    }

    fn step_period(&mut self) {
        self.step();
    }

    fn diagnostics(&self) -> Vec<(&'static str, f64)> {
        // Only a scene with `robot.osc.position_limits` has the bound to report.
        match self.osc.gains().position_limits {
            Some(_) => vec![("workspace_clamps", self.osc.position_clamps() as f64)],
            None => Vec::new(),
        }
    }

    fn ended(&self) -> bool {
        self.ticks >= self.horizon
    }

    fn fault(&self) -> Option<&super::Fault> {
        self.fault.as_ref()
    }

    fn judge(&mut self, tree_succeeded: bool, stepped: &mut dyn FnMut(&Self)) -> super::Verdict {
        self.judging = true;
        let goal = self.goal.clone();
        let Some(cond) = goal.condition else {
            return super::Verdict {
                success: tree_succeeded,
                detail: String::new(),
                failed: (!tree_succeeded).then(|| "the tree did not succeed".to_owned()),
            };
        };
        let mut failed = if tree_succeeded {
            cond.why_not(self).map(|c| format!("{c} is false"))
        } else {
            Some("the tree did not succeed".to_owned())
        };
        if failed.is_none() && goal.hold_s > 0.0 {
            // Still true after the hold, with the arm standing still (and, by default, let go).
            if goal.release {
                self.set_command(ArmCommand {
                    delta: [0.0; 3],
                    grip: -1.0,
                });
            } else {
                self.set_motion([0.0; 3]);
            }
            // Never longer than the horizon (the check refuses such a hold; a hold from a
            // value that slipped past it still ends).
            let periods = ((goal.hold_s / self.control_dt_s()).round() as u64).min(self.horizon);
            let t0 = self.now();
            for _ in 0..periods {
                self.step();
                stepped(self);
                if let Some(f) = &self.fault {
                    failed = Some(f.to_string());
                    break;
                }
                if failed.is_none()
                    && let Some(c) = cond.why_not(self)
                {
                    failed = Some(format!(
                        "{c} became false {:.2} s into the {} s hold",
                        self.now() - t0,
                        goal.hold_s
                    ));
                }
            }
        }
        let mut detail = Vec::new();
        cond.detail(self, &mut detail);
        super::Verdict {
            success: failed.is_none(),
            detail: detail.join(" "),
            failed,
        }
    }

    fn final_positions(&self) -> Vec<(String, [f64; 3])> {
        self.object_names()
            .into_iter()
            .filter_map(|name| {
                let p = self.true_pose(&name)?.translation.vector;
                Some((name, [p.x, p.y, p.z]))
            })
            .collect()
    }

    fn record_trace(&mut self) {
        ArmEnv::record_trace(self);
    }

    fn trace(&self) -> Option<&Trace> {
        ArmEnv::trace(self)
    }
}
