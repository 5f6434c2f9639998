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

use std::collections::{BTreeMap, HashMap};
use std::sync::Arc;

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use serde::Deserialize;

use super::hand::{HandGeometry, detect_held};
use super::{ArmCommand, ArmScene, ArmView, Hand, Kinematics, Region};
use crate::control::{Osc, OscGains};
use crate::robot::{Frame, Model};
use crate::task::TaskError;
use crate::util::Checker;

/// One observation of the world: its named arrays (robosuite's observation dict).
pub type Observation = HashMap<String, Vec<f64>>;

/// The order a quaternion's four numbers come in.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum QuaternionOrder {
    /// Scalar first (MuJoCo's, Pinocchio's, ROS's `w` last is the other one).
    Wxyz,
    /// Scalar last (robosuite's observations, ROS's `geometry_msgs/Quaternion`, SciPy).
    Xyzw,
}

/// The scene file's `outside:` section: a world from outside, its observations and command.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Outside {
    /// What the world is, for reports (`robosuite 1.5.2 Stack, Sawyer`).
    pub world: String,
    /// The order of every quaternion in the observations.
    pub quaternion: QuaternionOrder,
    /// Which observation means what.
    pub observation: ObservationMap,
    /// What arbor hands back each control period.
    pub command: CommandMap,
    /// Each arm joint's reflected rotor inertia in the world's robot, kg m² (MuJoCo's
    /// `armature`), in `robot.arm_joints`'s order: the URDF carries none, and arbor's OSC needs
    /// the world's mass matrix at the torque level. Empty: none.
    #[serde(default)]
    pub armature: Vec<f64>,
}

/// Which observation key holds what.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObservationMap {
    /// The arm's joints.
    pub joints: JointKeys,
    /// The fingers.
    pub fingers: FingerKeys,
    /// The tool's pose, if the world reports it: checked against the forward kinematics.
    #[serde(default)]
    pub tool: Option<ToolKeys>,
    /// Each of the scene's movable objects' pose, by its name in the scene.
    pub objects: BTreeMap<String, PoseKeys>,
}

/// The arm's joint state, in `robot.arm_joints`'s order.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointKeys {
    /// Joint positions, rad.
    pub position: String,
    /// Joint velocities, rad/s.
    pub velocity: String,
}

/// The fingers' joints, one value per `robot.fingers` entry, in the world's own convention:
/// arbor's travel (0 open, positive closing, m) is `closing · (value − open)`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FingerKeys {
    /// Finger joint positions, m.
    pub position: String,
    /// Finger joint velocities, m/s (none: taken as still).
    #[serde(default)]
    pub velocity: Option<String>,
    /// Each finger's position with the hand open, m.
    pub open: Vec<f64>,
    /// Each finger's closing direction in the world's convention: 1 or −1.
    pub closing: Vec<f64>,
}

/// A pose: a position key (3 values, m) and an orientation key (a quaternion).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PoseKeys {
    /// Position, world frame, m.
    pub position: String,
    /// Orientation, a unit quaternion in `outside.quaternion`'s order.
    pub orientation: String,
}

/// The tool's reported pose and how far it may be from the model's forward kinematics.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ToolKeys {
    /// Position of the robot's `tool_frame`, world frame, m.
    pub position: String,
    /// Its orientation.
    pub orientation: String,
    /// Largest distance from the forward kinematics' tool position, m. Default 0.005.
    #[serde(default = "default_tolerance_m")]
    pub tolerance_m: f64,
    /// Largest angle from the forward kinematics' tool orientation, rad. Default 0.05.
    #[serde(default = "default_tolerance_rad")]
    pub tolerance_rad: f64,
}

fn default_tolerance_m() -> f64 {
    0.005
}

fn default_tolerance_rad() -> f64 {
    0.05
}

/// The level the command leaves arbor at.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Level {
    /// The task-space command (the grip point's displacement, the wrist's turn, the gripper),
    /// which the world's own controller executes.
    TaskSpace,
    /// Joint torques from arbor's OSC and robot model at the world's physics rate
    /// ([`ObservedArm::torques`]); the action holds the gripper only.
    Torque,
}

impl Level {
    /// The level as the scene file writes it.
    pub fn name(self) -> &'static str {
        match self {
            Level::TaskSpace => "task_space",
            Level::Torque => "torque",
        }
    }
}

/// One slot of the world's action vector.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum Slot {
    /// The grip point's displacement along world x, as a fraction of `max_step_m` in [−1, 1].
    Dx,
    /// … along y.
    Dy,
    /// … along z.
    Dz,
    /// The tool's turn about world x (axis-angle), as a fraction of `max_rotation_rad`.
    Rx,
    /// … about y.
    Ry,
    /// … about z.
    Rz,
    /// The gripper: `grip.close` or `grip.open`.
    Grip,
    /// Always 0: a slot the world takes that arbor leaves alone (a tilt the world's controller
    /// keeps as it finds it).
    Zero,
}

/// The world's action vector.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CommandMap {
    /// Task space or torque.
    pub level: Level,
    /// The action vector's slots, in order.
    pub action: Vec<Slot>,
    /// The displacement a full-scale `dx`/`dy`/`dz` asks of the world's controller, m; arbor's
    /// motion command (a fraction of `robot.osc.max_step_m`) is rescaled to it.
    #[serde(default)]
    pub max_step_m: Option<f64>,
    /// The turn a full-scale `rx`/`ry`/`rz` asks, rad.
    #[serde(default)]
    pub max_rotation_rad: Option<f64>,
    /// The gripper's two values.
    pub grip: GripValues,
}

/// What the world's gripper slot takes.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GripValues {
    /// Closes it.
    pub close: f64,
    /// Opens it.
    pub open: f64,
}

impl Outside {
    /// Every observation key the section maps, sorted, each once.
    pub fn keys(&self) -> Vec<String> {
        let o = &self.observation;
        let mut k = vec![
            o.joints.position.clone(),
            o.joints.velocity.clone(),
            o.fingers.position.clone(),
        ];
        k.extend(o.fingers.velocity.clone());
        if let Some(t) = &o.tool {
            k.extend([t.position.clone(), t.orientation.clone()]);
        }
        for p in o.objects.values() {
            k.extend([p.position.clone(), p.orientation.clone()]);
        }
        k.sort();
        k.dedup();
        k
    }

    /// Checks the section against its scene: every movable object mapped, one finger value per
    /// finger, an action the level can fill.
    pub fn check(&self, scene: &ArmScene, c: &mut Checker) {
        let o = &self.observation;
        c.under("observation", |c| {
            for (field, key) in [
                ("joints.position", &o.joints.position),
                ("joints.velocity", &o.joints.velocity),
                ("fingers.position", &o.fingers.position),
            ] {
                if key.is_empty() {
                    c.fail(field, "name the observation's key");
                }
            }
            let n = scene.robot.fingers.len();
            for (field, v) in [("fingers.open", &o.fingers.open), ("fingers.closing", &o.fingers.closing)] {
                if v.len() != n {
                    c.fail(field, format!("{} values for {n} fingers (robot.fingers)", v.len()));
                }
            }
            c.finite_all("fingers.open", &o.fingers.open);
            if o.fingers.closing.iter().any(|s| s.abs() != 1.0) {
                c.fail("fingers.closing", "each is 1 or -1");
            }
            if let Some(t) = &o.tool {
                c.positive("tool.tolerance_m", t.tolerance_m);
                c.positive("tool.tolerance_rad", t.tolerance_rad);
            }
            for name in o.objects.keys() {
                if !scene.objects.iter().any(|(n, _)| n == name) {
                    c.fail(
                        &format!("objects.{name}"),
                        format!("the scene has no movable object `{name}` (objects: {})", movable(scene).join(", ")),
                    );
                }
            }
            for (name, _) in scene.objects.iter() {
                if !o.objects.contains_key(name) {
                    c.fail("objects", format!("no keys for the scene's object `{name}`: map its position and orientation"));
                }
            }
        });
        if !self.armature.is_empty() && self.armature.len() != scene.robot.arm_joints.len() {
            c.fail(
                "armature",
                format!(
                    "{} values for {} arm joints (robot.arm_joints)",
                    self.armature.len(),
                    scene.robot.arm_joints.len()
                ),
            );
        }
        c.non_negative_all("armature", &self.armature);
        if scene.clutter.count > 0 {
            c.fail("clutter.count", "a world from outside places its own objects: map them in `outside.observation.objects` instead of clutter");
        }
        c.under("command", |c| self.command.check(c));
    }
}

fn movable(scene: &ArmScene) -> Vec<String> {
    scene.objects.iter().map(|(n, _)| n.to_owned()).collect()
}

impl CommandMap {
    fn check(&self, c: &mut Checker) {
        if self.action.is_empty() {
            c.fail("action", "name the action vector's slots");
        }
        for (k, s) in self.action.iter().enumerate() {
            if *s != Slot::Zero && self.action[..k].contains(s) {
                c.fail("action", format!("slot `{s:?}` twice").to_lowercase());
            }
        }
        let moves = self
            .action
            .iter()
            .any(|s| matches!(s, Slot::Dx | Slot::Dy | Slot::Dz));
        let turns = self
            .action
            .iter()
            .any(|s| matches!(s, Slot::Rx | Slot::Ry | Slot::Rz));
        match self.level {
            Level::TaskSpace => {
                match self.max_step_m {
                    Some(m) => c.positive("max_step_m", m),
                    None if moves => c.fail(
                        "max_step_m",
                        "the world controller's full-scale step, m, is needed for dx, dy, dz",
                    ),
                    None => {}
                }
                match self.max_rotation_rad {
                    Some(r) => c.positive("max_rotation_rad", r),
                    None if turns => c.fail(
                        "max_rotation_rad",
                        "the world controller's full-scale turn, rad, is needed for rx, ry, rz",
                    ),
                    None => {}
                }
            }
            Level::Torque => {
                if moves || turns {
                    c.fail("action", "at the torque level the arm's torques come from arbor's OSC each physics step; the action holds `grip` only");
                }
            }
        }
        c.finite("grip.close", self.grip.close);
        c.finite("grip.open", self.grip.open);
        if self.grip.close == self.grip.open {
            c.fail("grip", "close and open are the same value");
        }
    }
}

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
        self.osc =
            osc_at(&self.know, &self.kinematics.q).map_err(|e| ObservationError::Missing {
                key: self.outside.observation.joints.position.clone(),
                what: format!("the arm's joints: {e}"),
                have: String::new(),
            })?;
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

    /// The world's action for the command the tree has just set, one control period: the
    /// grip point's displacement rescaled to the world controller's step, the turn that takes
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
        let scale =
            self.know.gains.max_step_m / cm.max_step_m.unwrap_or(self.know.gains.max_step_m);
        let delta = to_base
            * Vector3::from(c.delta.map(|x| {
                if x.is_finite() {
                    x.clamp(-1.0, 1.0)
                } else {
                    0.0
                }
            }))
            * scale;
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
    let movable = movable(scene);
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

/// The `n` values of key `key`, finite.
fn array(obs: &Observation, key: &str, n: usize, what: &str) -> Result<Vec<f64>, ObservationError> {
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
fn pose(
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

impl crate::bt::Context for ObservedArm {
    fn now_s(&self) -> f64 {
        self.now()
    }
}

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
        self.know.sizes.get(name).copied()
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
        })?;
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
