//! An arm world arbor does not simulate: robosuite's MuJoCo, another simulator, or a robot's
//! state stream. The scene file's `outside:` section says what each of the world's observations
//! means (which key holds the joints, the fingers, the tool, each object; the quaternion order)
//! and what command the world takes back (its action vector, slot by slot, at the task-space or
//! the torque level). [`ObservedArm`] is the [`ArmView`] of such a world: each control period it
//! takes in one observation, the tree's leaves read it exactly as they read arbor's own world
//! (the encoders through the robot model, the camera's poses) and set a command, which
//! [`ObservedArm::action`] turns into the world's action. At the torque level arbor's own OSC
//! computes the arm's joint torques at the world's physics rate ([`ObservedArm::torques`]).
//!
//! Frames and units: positions in the world frame of the scene file (the robot's `base` is
//! where it stands in it), metres; quaternions in the order `outside.quaternion` states; joint
//! positions in rad in `robot.arm_joints`'s order. Where the world reports the tool's pose too,
//! every observation is checked against the robot model's forward kinematics of the observed
//! joints, so a wrong quaternion order, joint order, unit or base is refused at once, naming
//! the keys, not found out as a failed grasp.
//!
//! | file | job |
//! | --- | --- |
//! | `map.rs` | the section's types and checks |
//! | `read.rs` | a pose from one observation, in the stated quaternion order |
//! | `view.rs` | the [`ArmView`] of it |

mod map;
mod read;
mod view;

use std::collections::HashMap;
use std::sync::Arc;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use crate::task::observed::{Observation, ObservationError};
pub use map::{
    CommandMap, FingerKeys, GripValues, JointKeys, Level, ObservationMap, Outside, PoseKeys,
    QuaternionOrder, Slot, ToolKeys,
};

use super::hand::{HandGeometry, detect_held};
use super::{ArmCommand, ArmScene, ArmView, Hand, Kinematics, Region};
use crate::control::{Osc, OscGains};
use crate::robot::{Frame, Model};
use crate::task::TaskError;
use crate::task::observed::array;
use read::pose;

/// The robot as arbor models it, and the scene file's knowledge of the world.
struct Knowledge {
    model: Arc<Model>,
    base: Isometry3<f64>,
    /// Model index of each arm joint, in `robot.arm_joints`'s order.
    arm: Vec<usize>,
    fingers: Vec<usize>,
    tool: Frame,
    closing_in_tool: Vector3<f64>,
    hand: Hand,
    gains: OscGains,
    q0: Vec<f64>,
    sizes: HashMap<String, [f64; 3]>,
    /// The movable objects, in the scene's order.
    movable: Vec<String>,
    fixtures: Vec<(String, Isometry3<f64>)>,
    regions: Vec<(String, Region)>,
    table_top_z: f64,
    control_dt_s: f64,
}

/// The arm's view of a world from outside, one observation at a time.
pub struct ObservedArm {
    know: Knowledge,
    outside: Outside,
    /// The scene's `ros2:` section, if any.
    ros2: Option<crate::ros2::Ros2Settings>,
    /// The physics step of arbor's model of the world, s (a torque-level world over ROS 2 is
    /// stepped at it).
    physics_dt_s: f64,
    /// The OSC's goals (the yaw turned at its rate limit); at the torque level its torques too.
    /// Made afresh from each episode's first observation, so it holds the start orientation
    /// and posture the world started in.
    osc: Osc,
    kinematics: Kinematics,
    qd: Vec<f64>,
    objects: HashMap<String, Isometry3<f64>>,
    ticks: u64,
    command: ArmCommand,
    closed_for: u64,
    refused: u64,
    held: Vec<bool>,
}

impl ObservedArm {
    /// The view of `scene`'s world from outside (its `outside:` section), with `model` its robot.
    pub fn new(scene: &ArmScene, model: Arc<Model>) -> Result<ObservedArm, TaskError> {
        let outside = scene.outside.clone().ok_or_else(|| {
            TaskError::Config(
                "the scene has no `outside:` section: arbor simulates it itself".into(),
            )
        })?;
        let mut model = model;
        if !outside.armature.is_empty() {
            let mut m = (*model).clone();
            for (name, &a) in scene.robot.arm_joints.iter().zip(&outside.armature) {
                if let Some(i) = m.joint_index(name) {
                    m.bodies[i].armature = a;
                }
            }
            model = Arc::new(m);
        }
        let know = knowledge(scene, model)?;
        let kinematics = kinematics_of(&know, know.q0.clone());
        let osc = osc_at(&know, &kinematics.q)?;
        Ok(ObservedArm {
            ros2: scene.ros2.clone(),
            physics_dt_s: scene.sim.dt_s,
            held: vec![false; know.movable.len()],
            qd: vec![0.0; know.model.dof()],
            know,
            outside,
            osc,
            kinematics,
            objects: HashMap::new(),
            ticks: 0,
            command: open_command(),
            closed_for: 0,
            refused: 0,
        })
    }

    /// The scene file's `ros2:` section, if it has one.
    pub fn ros2(&self) -> Option<&crate::ros2::Ros2Settings> {
        self.ros2.as_ref()
    }

    /// The physics step of arbor's model of the world, s.
    pub fn physics_dt_s(&self) -> f64 {
        self.physics_dt_s
    }

    /// The gripper's command value in `action` (its `grip` slot), at any level.
    pub fn grip_of(&self, action: &[f64]) -> f64 {
        let cm = &self.outside.command;
        (cm.action.iter().zip(action))
            .find(|(s, _)| **s == Slot::Grip)
            .map_or(cm.grip.open, |(_, &a)| a)
    }

    /// A task-space `action` (as [`ObservedArm::action`] gives it) as what it asks of the
    /// coming period: the grip point's displacement (m) and the tool's turn (axis-angle, rad),
    /// both in the robot's base frame, and the gripper's command value; `None` at the torque
    /// level.
    pub fn displacement_of(&self, action: &[f64]) -> Option<([f64; 3], [f64; 3], f64)> {
        let cm = &self.outside.command;
        if cm.level != Level::TaskSpace {
            return None;
        }
        let step = cm.max_step_m.unwrap_or(self.know.gains.max_step_m);
        let turn = cm.max_rotation_rad.unwrap_or(1.0);
        let (mut d, mut r, mut grip) = ([0.0; 3], [0.0; 3], cm.grip.open);
        for (s, &a) in cm.action.iter().zip(action) {
            match s {
                Slot::Dx => d[0] = a * step,
                Slot::Dy => d[1] = a * step,
                Slot::Dz => d[2] = a * step,
                Slot::Rx => r[0] = a * turn,
                Slot::Ry => r[1] = a * turn,
                Slot::Rz => r[2] = a * turn,
                Slot::Grip => grip = a,
                Slot::Zero => {}
            }
        }
        Some((d, r, grip))
    }

    /// The robot's name in arbor's model of it (a dataset's `robot_type`).
    pub fn robot_name(&self) -> &str {
        &self.know.model.name
    }

    /// The scene's `outside:` section.
    pub fn outside(&self) -> &Outside {
        &self.outside
    }

    /// Starts an episode at the world's first observation: the command is the open hand at
    /// rest, the OSC holds the tool's orientation and the arm's posture as observed.
    pub fn reset(&mut self, obs: &Observation) -> Result<(), ObservationError> {
        self.ticks = 0;
        self.command = open_command();
        self.closed_for = 0;
        self.refused = 0;
        self.held = vec![false; self.know.movable.len()];
        self.observe(obs)?;
        // The joints and the tool frame were found when the view was made.
        self.osc = osc_at(&self.know, &self.kinematics.q).expect("the OSC was made once already");
        Ok(())
    }

    /// Takes in one observation: the joints through the model's forward kinematics (checked
    /// against the reported tool pose), the objects' poses, and the gripper's object detection.
    pub fn observe(&mut self, obs: &Observation) -> Result<(), ObservationError> {
        let (q, qd) = self.joint_state(obs)?;
        let kinematics = kinematics_of(&self.know, q);
        if let Some(t) = &self.outside.observation.tool {
            let seen = pose(
                obs,
                &t.position,
                &t.orientation,
                "the tool",
                self.outside.quaternion,
            )?;
            let d = (seen.translation.vector - kinematics.tool.translation.vector).norm();
            let a = seen.rotation.angle_to(&kinematics.tool.rotation);
            if d > t.tolerance_m || a > t.tolerance_rad {
                return Err(ObservationError::ToolMismatch {
                    position: t.position.clone(),
                    orientation: t.orientation.clone(),
                    distance_mm: d * 1e3,
                    angle_deg: a.to_degrees(),
                    tolerance_mm: t.tolerance_m * 1e3,
                    tolerance_deg: t.tolerance_rad.to_degrees(),
                });
            }
        }
        let mut objects = HashMap::new();
        for (name, keys) in &self.outside.observation.objects {
            let what = format!("object `{name}`");
            let p = pose(
                obs,
                &keys.position,
                &keys.orientation,
                &what,
                self.outside.quaternion,
            )?;
            objects.insert(name.clone(), p);
        }
        self.kinematics = kinematics;
        self.qd = qd;
        self.objects = objects;
        let held = detect_held(self, &self.know.movable, &self.held, self.closed_for > 0);
        self.held = held;
        Ok(())
    }

    /// The joint state of an observation as the model's full joint vector: the arm's joints
    /// and the fingers' travel (0 open, positive closing).
    fn joint_state(&self, obs: &Observation) -> Result<(Vec<f64>, Vec<f64>), ObservationError> {
        let m = &self.outside.observation;
        let n = self.know.arm.len();
        let q = array(obs, &m.joints.position, n, "the arm's joint positions")?;
        let qd = array(obs, &m.joints.velocity, n, "the arm's joint velocities")?;
        let f = &m.fingers;
        let nf = self.know.fingers.len();
        let fq = array(obs, &f.position, nf, "the finger positions")?;
        let fqd = match &f.velocity {
            Some(k) => array(obs, k, nf, "the finger velocities")?,
            None => vec![0.0; nf],
        };
        let mut full_q = vec![0.0; self.know.model.dof()];
        let mut full_qd = vec![0.0; self.know.model.dof()];
        for (k, &i) in self.know.arm.iter().enumerate() {
            full_q[i] = q[k];
            full_qd[i] = qd[k];
        }
        for (k, &i) in self.know.fingers.iter().enumerate() {
            full_q[i] = f.closing[k] * (fq[k] - f.open[k]);
            full_qd[i] = f.closing[k] * fqd[k];
        }
        Ok((full_q, full_qd))
    }

    /// The world's action for the command the tree has just set, once a control period: the
    /// grip point's displacement to the OSC's goal (kept in `robot.osc.position_limits`'s box)
    /// as a fraction of the world controller's step, the turn that takes
    /// the tool to the OSC's orientation goal (the start orientation turned by the yaw asked
    /// for, at its rate limit), and the gripper; each in the robot base's frame.
    pub fn action(&mut self) -> Vec<f64> {
        let c = self.command;
        self.closed_for = if c.grip > 0.0 { self.closed_for + 1 } else { 0 };
        let grip = self.grip_position();
        self.osc.set_delta(&grip, &c.delta);
        let cm = &self.outside.command;
        if cm.level == Level::TaskSpace {
            self.osc.advance(self.know.control_dt_s);
        }
        let to_base = self.know.base.rotation.inverse();
        // The displacement to the OSC's goal, which `robot.osc.position_limits` keeps in its
        // box: a learned leaf that wanders stops at the box's walls here too.
        let full_scale = cm.max_step_m.unwrap_or(self.know.gains.max_step_m);
        let delta = to_base * (self.osc.goal() - grip) / full_scale;
        let turn = to_base
            * (self.osc.rotation_now() * self.kinematics.tool.rotation.inverse()).scaled_axis()
            / cm.max_rotation_rad.unwrap_or(1.0);
        cm.action
            .iter()
            .map(|s| match s {
                Slot::Dx => delta.x.clamp(-1.0, 1.0),
                Slot::Dy => delta.y.clamp(-1.0, 1.0),
                Slot::Dz => delta.z.clamp(-1.0, 1.0),
                Slot::Rx => turn.x.clamp(-1.0, 1.0),
                Slot::Ry => turn.y.clamp(-1.0, 1.0),
                Slot::Rz => turn.z.clamp(-1.0, 1.0),
                Slot::Grip => {
                    if c.grip > 0.0 {
                        cm.grip.close
                    } else {
                        cm.grip.open
                    }
                }
                Slot::Zero => 0.0,
            })
            .collect()
    }

    /// Torque level: the arm's joint torques (N m, `robot.arm_joints`'s order) for the joint
    /// state of `obs`, one physics step of `dt_s` on: arbor's OSC toward its goals, with the
    /// model's gravity and Coriolis terms, within the torque limits.
    pub fn torques(&mut self, obs: &Observation, dt_s: f64) -> Result<Vec<f64>, ObservationError> {
        let (q, qd) = self.joint_state(obs)?;
        self.osc.advance(dt_s);
        let m = &self.know.model;
        let poses = m.forward(&self.know.base, &q);
        let bias = m.bias_torques(&poses, &qd, &crate::robot::GRAVITY);
        let tau = self.osc.torques(m, &poses, &q, &qd, &bias);
        Ok(self.know.arm.iter().map(|&i| tau[i]).collect())
    }

    /// Control periods taken in so far this episode.
    pub fn ticks(&self) -> u64 {
        self.ticks
    }

    /// Counts a control period: the clock of the view.
    pub fn advance(&mut self) {
        self.ticks += 1;
    }

    /// The OSC's position goal, world frame.
    pub fn goal(&self) -> Vector3<f64> {
        self.osc.goal()
    }

    fn geometry(&self) -> HandGeometry<'_> {
        HandGeometry {
            model: &self.know.model,
            fingers: &self.know.fingers,
            closing_in_tool: self.know.closing_in_tool,
            hand: &self.know.hand,
            wrist: self.know.tool.body,
        }
    }

    /// Every named body a leaf may turn the fingers clear of: the movable objects and the
    /// fixtures.
    fn named(&self) -> Vec<String> {
        (self.know.movable.iter().cloned())
            .chain(self.know.fixtures.iter().map(|(n, _)| n.clone()))
            .collect()
    }
}

fn open_command() -> ArmCommand {
    ArmCommand {
        delta: [0.0; 3],
        grip: -1.0,
    }
}

/// The scene file's robot and its fixed world, as arbor models them.
fn knowledge(scene: &ArmScene, model: Arc<Model>) -> Result<Knowledge, TaskError> {
    let rb = &scene.robot;
    let joint = |n: &str| {
        model
            .joint_index(n)
            .ok_or_else(|| TaskError::Config(format!("robot `{}` has no joint `{n}`", model.name)))
    };
    let arm = rb
        .arm_joints
        .iter()
        .map(|n| joint(n))
        .collect::<Result<Vec<_>, _>>()?;
    let fingers = rb
        .fingers
        .iter()
        .map(|n| joint(n))
        .collect::<Result<Vec<_>, _>>()?;
    let tool = model
        .frame(&rb.tool_frame)
        .ok_or_else(|| {
            TaskError::Config(format!(
                "robot `{}` has no frame `{}`",
                model.name, rb.tool_frame
            ))
        })?
        .clone();
    let closing = match model.frame(&rb.hand.closing_frame) {
        Some(f) => f.offset,
        None => Isometry3::identity(),
    };
    let closing_in_tool =
        (tool.offset.inverse() * closing).rotation * Vector3::from(rb.hand.closing_axis);
    let [roll, pitch, yaw] = rb.base_rpy;
    let base = Isometry3::from_parts(
        Translation3::new(rb.base[0], rb.base[1], rb.base[2]),
        UnitQuaternion::from_euler_angles(roll, pitch, yaw),
    );
    let mut q0 = vec![0.0; model.dof()];
    for (k, &i) in arm.iter().enumerate() {
        q0[i] = rb.q0[k];
    }
    let statics = scene.statics();
    let mut sizes = statics.sizes;
    let movable = map::movable(scene);
    for (name, o) in scene.objects.iter() {
        sizes.insert(name.to_owned(), o.shape.half());
    }
    Ok(Knowledge {
        base,
        arm,
        fingers,
        tool,
        closing_in_tool,
        hand: rb.hand.clone(),
        gains: rb.osc.clone(),
        q0,
        sizes,
        movable,
        fixtures: statics.poses,
        regions: statics.regions,
        table_top_z: scene.tables.0[0].1.top_z,
        control_dt_s: 1.0 / scene.control_hz,
        model,
    })
}

fn kinematics_of(know: &Knowledge, q: Vec<f64>) -> Kinematics {
    let poses = know.model.forward(&know.base, &q);
    let tool = know.model.frame_pose(&poses, &know.tool);
    let fingers = know.fingers.iter().map(|&i| q[i]).collect();
    Kinematics {
        q,
        poses,
        tool,
        fingers,
    }
}

fn osc_at(know: &Knowledge, q: &[f64]) -> Result<Osc, TaskError> {
    let names: Vec<&str> = know
        .arm
        .iter()
        .map(|&i| know.model.bodies[i].joint.as_str())
        .collect();
    Osc::new(
        &know.model,
        &names,
        &know.tool.name,
        know.gains.clone(),
        &know.base,
        q,
    )
    .map_err(|e| TaskError::Config(e.to_string()))
}
