//! The `outside:` section of an arm scene file, typed and checked against its scene: which
//! observation key holds what, the quaternion order, the world's action vector.

use std::collections::BTreeMap;

use serde::Deserialize;

use crate::task::arm::ArmScene;
use crate::util::Checker;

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

pub(super) fn movable(scene: &ArmScene) -> Vec<String> {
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
