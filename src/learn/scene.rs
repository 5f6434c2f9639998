//! The one registry of what a learned leaf observes and commands, per scene: named observation
//! features (parsed once at load into cheap evaluators) and the action vector with the bounds the
//! guard enforces. Dataset recording writes the same features, so a recorded column and a
//! model's input are the same numbers by construction.

use crate::bt::Context;
use crate::task::{ArmCommand, ArmEnv, HockeyEnv};

/// Why a learned leaf's observation or action cannot be made in a scene.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FeatureError {
    /// A feature name the scene does not know.
    #[error("unknown observation feature `{name}` (the {scene} scene has {known})")]
    Unknown {
        /// The name as written.
        name: String,
        /// The scene, for the message.
        scene: &'static str,
        /// The features it has.
        known: String,
    },
    /// `puck_at_x` without a line's x after it.
    #[error("`{0}`: expected a line's x in metres after `puck_at_x` (e.g. `puck_at_x-0.6`)")]
    Line(String),
    /// An observation port that lists nothing.
    #[error("the observation names no features")]
    Empty,
    /// A feature of an object the scene does not have.
    #[error("the scene has no object `{0}`")]
    NoObject(String),
    /// A feature of a fixed width the robot cannot fill.
    #[error("`{feature}` is seven joints wide and this arm drives {joints}")]
    Width {
        /// The feature.
        feature: &'static str,
        /// The arm's joints.
        joints: usize,
    },
    /// An `action` port that is not a prefix of the scene's action.
    #[error("`action` [{given}] is not an action of this scene: give {offered}")]
    Action {
        /// The components as written.
        given: String,
        /// What the scene offers.
        offered: String,
    },
}

/// A scene a learned leaf can act in.
pub trait PolicyScene: Context + Sized + 'static {
    /// A parsed observation feature.
    type Feature: Clone + std::fmt::Debug + Send + Sync + 'static;

    /// Everything the leaves' last command set in the control layer, so an expert ticked in
    /// shadow (DAgger) sees its own last command, not the learner's.
    type Command: Clone + Send;

    /// The control layer's command state now.
    fn command_state(&self) -> Self::Command;

    /// Puts back a command state taken by [`PolicyScene::command_state`].
    fn restore_command(&mut self, c: &Self::Command);

    /// The command state an expert ticked in shadow starts its tick from, given its own last
    /// one: that, unless part of it is a goal the learner's state must set (the arm's yaw).
    fn shadow_command(&self, own: &Self::Command) -> Self::Command {
        own.clone()
    }

    /// Parses a feature name into its evaluator and its component names (`ee_to_cubeA.x`, …);
    /// an error lists what the scene offers.
    fn feature(name: &str) -> Result<(Self::Feature, Vec<String>), FeatureError>;

    /// Appends the feature's value now; an error if it does not exist in this scene (an object
    /// of another name).
    fn observe(&self, f: &Self::Feature, out: &mut Vec<f32>) -> Result<(), FeatureError>;

    /// The features a recording writes for this scene.
    fn recorded_features(&self) -> Vec<String>;

    /// Names of the action's components.
    fn action_names() -> &'static [&'static str];

    /// How many of the action's leading components a learned leaf returns unless its `action`
    /// port names more (the arm: dx, dy, dz, grip, and dyaw only when the leaf turns the wrist).
    /// All of them by default.
    fn default_action_width() -> usize {
        Self::action_names().len()
    }

    /// Per action component, the range outside which the guard refuses the action. Wider than
    /// the command's own range: the command saturates, the guard catches garbage.
    fn action_bounds() -> &'static [(f32, f32)];

    /// Per action component, the command's own range (what an agent's action space is):
    /// beyond it the command saturates. The guard's bounds by default.
    fn action_range() -> &'static [(f32, f32)] {
        Self::action_bounds()
    }

    /// The command last set, as an action vector (what a recording stores as `action`).
    fn action(&self) -> Vec<f32>;

    /// Keeps the tool's orientation on the named object while a policy commands the rest (the
    /// arm's fingers square to a cube's faces); nothing by default.
    fn hold_orientation(&mut self, _object: &str) {}

    /// Commands an action the guard has passed: the first `a.len()` components of
    /// [`PolicyScene::action_names`], at least [`PolicyScene::default_action_width`].
    fn act(&mut self, a: &[f32]);

    /// Counts an action the guard refused.
    fn refuse_action(&mut self);

    /// Actions refused so far.
    fn actions_refused(&self) -> u64;
}

/// The features a recording of `scene` holds: the scene's own, then each of `extra` it lacks.
pub fn recorded_features<S: PolicyScene>(scene: &S, extra: &[String]) -> Vec<String> {
    let mut names = scene.recorded_features();
    for name in extra {
        if !names.contains(name) {
            names.push(name.clone());
        }
    }
    names
}

/// The features the learned leaves (`policy`, `agent`) of `plan` observe, in tree order, each
/// once: what a dataset recorded from the tree must hold to train them again.
pub fn observed_features(plan: &crate::bt::Plan) -> Vec<String> {
    let mut names: Vec<String> = Vec::new();
    for n in plan.learned_leaves() {
        for name in list_items(n.literal_str("observation").unwrap_or_default()) {
            if !names.iter().any(|m| m == name) {
                names.push(name.to_owned());
            }
        }
    }
    names
}

/// The dataset layout of a scene's recordings: its recorded features (with `extra`) and action.
pub fn dataset_spec<S: PolicyScene>(
    scene: &S,
    extra: &[String],
    control_hz: f64,
    robot_type: &str,
) -> Result<crate::record::dataset::DatasetSpec, FeatureError> {
    let mut features = Vec::new();
    for name in recorded_features(scene, extra) {
        let (_, comps) = S::feature(&name)?;
        features.push((name, comps));
    }
    Ok(crate::record::dataset::DatasetSpec {
        fps: control_hz.round() as u32,
        robot_type: robot_type.to_owned(),
        features,
        action: S::action_names().iter().map(|s| s.to_string()).collect(),
    })
}

/// The names of a comma- or space-separated list, as a learned leaf's ports write them.
pub fn list_items(list: &str) -> impl Iterator<Item = &str> {
    list.split([',', ' ']).filter(|s| !s.is_empty())
}

/// The width of the action an `action` port declares: the scene's action components, in order,
/// from the first to at least the default width (empty: the default). An error names what the
/// scene offers.
pub fn parse_action<S: PolicyScene>(list: &str) -> Result<usize, FeatureError> {
    let names = S::action_names();
    let default = S::default_action_width();
    let given: Vec<&str> = list_items(list).collect();
    if given.is_empty() {
        return Ok(default);
    }
    let offered = (default..=names.len())
        .map(|k| format!("[{}]", names[..k].join(", ")))
        .collect::<Vec<_>>()
        .join(" or ");
    if given.len() < default || given.len() > names.len() || given != names[..given.len()] {
        return Err(FeatureError::Action {
            given: given.join(", "),
            offered,
        });
    }
    Ok(given.len())
}

/// The observation of `features` now, into `out` (cleared first); the first feature that
/// cannot be made is the error.
pub fn observe_all<S: PolicyScene>(
    scene: &S,
    features: &[S::Feature],
    out: &mut Vec<f32>,
) -> Result<(), FeatureError> {
    out.clear();
    features.iter().try_for_each(|f| scene.observe(f, out))
}

/// Parses every feature of a comma- or space-separated list, with the total width.
pub fn parse_features<S: PolicyScene>(
    list: &str,
) -> Result<(Vec<S::Feature>, Vec<String>), FeatureError> {
    let mut feats = Vec::new();
    let mut names = Vec::new();
    for n in list_items(list) {
        let (f, comps) = S::feature(n)?;
        feats.push(f);
        names.extend(comps);
    }
    if feats.is_empty() {
        return Err(FeatureError::Empty);
    }
    Ok((feats, names))
}

fn xyz(name: &str) -> Vec<String> {
    ["x", "y", "z"]
        .iter()
        .map(|c| format!("{name}.{c}"))
        .collect()
}

fn indexed(name: &str, n: usize) -> Vec<String> {
    (0..n).map(|i| format!("{name}.{i}")).collect()
}

/// An observation of the arm scene.
#[derive(Clone, Debug, PartialEq)]
pub enum ArmFeature {
    /// `ee_to_<object>`: from the grip point to the object's centre, m (seed 001's input).
    EeTo(String),
    /// `<object>_position`: the object's centre, world frame, m.
    Position(String),
    /// `grip_position`: the grip point, world frame, m.
    Grip,
    /// `grip_height`: the grip point above the table top, m.
    GripHeight,
    /// `gripper_fingers`: both finger joints, m (0 open, positive closing).
    Fingers,
    /// `misalignment_<object>`: how far the fingers are from closing square to its faces, rad.
    Misalignment(String),
    /// `face_yaw_<object>`: sin 4θ and cos 4θ of the turn θ about the vertical that squares
    /// the fingers to its nearest faces. Signed, so it says which way to turn, and continuous
    /// where θ jumps from π/4 to −π/4 (a cube has four faces: 4θ is the angle of a full turn).
    FaceYaw(String),
    /// `goal_face_yaw_<object>`: the same for the OSC's orientation goal, the yaw last asked
    /// for: what is left to command, where `face_yaw_` is what the tool still lags.
    GoalFaceYaw(String),
    /// `joint_positions`: the seven arm joints, rad.
    JointPositions,
    /// `joint_velocities`: the seven arm joints, rad/s.
    JointVelocities,
}

const ARM_FEATURES: &str = "ee_to_<object>, <object>_position, misalignment_<object>, face_yaw_<object>, goal_face_yaw_<object>, grip_position, grip_height, gripper_fingers, joint_positions, joint_velocities";

impl PolicyScene for ArmEnv {
    type Feature = ArmFeature;
    type Command = (ArmCommand, f64);

    fn command_state(&self) -> (ArmCommand, f64) {
        (self.command(), self.osc.yaw())
    }

    fn restore_command(&mut self, c: &(ArmCommand, f64)) {
        self.set_command(c.0);
        self.osc.set_yaw(c.1);
    }

    fn shadow_command(&self, own: &(ArmCommand, f64)) -> (ArmCommand, f64) {
        // The yaw goal is where the wrist is being turned to, and the learner has turned it:
        // the expert's turn (its dyaw label) is from there, as the learner observes it
        // (`goal_face_yaw_`), not from the yaw the expert last asked for, which can sit a face
        // pair away from the learner's.
        (own.0, self.osc.yaw())
    }

    fn feature(name: &str) -> Result<(ArmFeature, Vec<String>), FeatureError> {
        let f = if let Some(o) = name.strip_prefix("ee_to_").filter(|o| !o.is_empty()) {
            ArmFeature::EeTo(o.to_owned())
        } else if name == "grip_position" {
            ArmFeature::Grip
        } else if name == "grip_height" {
            ArmFeature::GripHeight
        } else if let Some(o) = name.strip_prefix("misalignment_").filter(|o| !o.is_empty()) {
            ArmFeature::Misalignment(o.to_owned())
        } else if let Some(o) = name
            .strip_prefix("goal_face_yaw_")
            .filter(|o| !o.is_empty())
        {
            ArmFeature::GoalFaceYaw(o.to_owned())
        } else if let Some(o) = name.strip_prefix("face_yaw_").filter(|o| !o.is_empty()) {
            ArmFeature::FaceYaw(o.to_owned())
        } else if let Some(o) = name.strip_suffix("_position").filter(|o| !o.is_empty()) {
            ArmFeature::Position(o.to_owned())
        } else {
            match name {
                "gripper_fingers" => ArmFeature::Fingers,
                "joint_positions" => ArmFeature::JointPositions,
                "joint_velocities" => ArmFeature::JointVelocities,
                _ => {
                    return Err(FeatureError::Unknown {
                        name: name.to_owned(),
                        scene: "stacking",
                        known: ARM_FEATURES.to_owned(),
                    });
                }
            }
        };
        let comps = match &f {
            ArmFeature::Fingers => vec![format!("{name}.left"), format!("{name}.right")],
            ArmFeature::GripHeight | ArmFeature::Misalignment(_) => vec![name.to_owned()],
            ArmFeature::FaceYaw(_) | ArmFeature::GoalFaceYaw(_) => {
                vec![format!("{name}.sin4"), format!("{name}.cos4")]
            }
            ArmFeature::JointPositions | ArmFeature::JointVelocities => indexed(name, 7),
            _ => xyz(name),
        };
        Ok((f, comps))
    }

    fn observe(&self, f: &ArmFeature, out: &mut Vec<f32>) -> Result<(), FeatureError> {
        let object = |o: &str| {
            self.estimated_position(o)
                .ok_or_else(|| FeatureError::NoObject(o.to_owned()))
        };
        let v3 = |out: &mut Vec<f32>, v: nalgebra::Vector3<f64>| {
            out.extend([v.x as f32, v.y as f32, v.z as f32])
        };
        match f {
            ArmFeature::EeTo(o) => v3(out, object(o)? - self.grip_position()),
            ArmFeature::Position(o) => v3(out, object(o)?),
            ArmFeature::Grip => v3(out, self.grip_position()),
            ArmFeature::Misalignment(o) => {
                object(o)?;
                out.push(self.finger_misalignment(o) as f32)
            }
            ArmFeature::FaceYaw(o) | ArmFeature::GoalFaceYaw(o) => {
                object(o)?;
                let goal = matches!(f, ArmFeature::GoalFaceYaw(_));
                let (s, c) = (4.0 * self.finger_yaw_to(o, goal)).sin_cos();
                out.extend([s as f32, c as f32]);
            }
            ArmFeature::GripHeight => {
                out.push((self.grip_position().z - self.table_top_z()) as f32)
            }
            ArmFeature::Fingers => out.extend(self.fingers().iter().map(|&x| x as f32)),
            ArmFeature::JointPositions | ArmFeature::JointVelocities => {
                let s = self.world.robot_state(self.robot);
                let v = if matches!(f, ArmFeature::JointPositions) {
                    &s.q
                } else {
                    &s.qd
                };
                // Declared seven wide (seed 001's arms); the arm's own joints, base to tool.
                let arm = self.osc.joints();
                if arm.len() != 7 {
                    return Err(FeatureError::Width {
                        feature: if matches!(f, ArmFeature::JointPositions) {
                            "joint_positions"
                        } else {
                            "joint_velocities"
                        },
                        joints: arm.len(),
                    });
                }
                out.extend(arm.iter().map(|&i| v[i] as f32));
            }
        }
        Ok(())
    }

    fn recorded_features(&self) -> Vec<String> {
        let objects = self.object_names();
        let mut v: Vec<String> = objects.iter().map(|o| format!("ee_to_{o}")).collect();
        v.extend(["gripper_fingers", "grip_position", "grip_height"].map(String::from));
        v.extend(objects.iter().map(|o| format!("{o}_position")));
        v.extend(objects.iter().map(|o| format!("misalignment_{o}")));
        v.extend(objects.iter().map(|o| format!("face_yaw_{o}")));
        v.extend(objects.iter().map(|o| format!("goal_face_yaw_{o}")));
        v.extend(["joint_positions", "joint_velocities"].map(String::from));
        v
    }

    fn hold_orientation(&mut self, object: &str) {
        self.align_fingers_with(object);
    }

    fn action_names() -> &'static [&'static str] {
        &["dx", "dy", "dz", "grip", "dyaw"]
    }

    fn default_action_width() -> usize {
        4
    }

    fn action_bounds() -> &'static [(f32, f32)] {
        &[(-1.5, 1.5); 5]
    }

    fn action_range() -> &'static [(f32, f32)] {
        // The OSC clamps each component of the motion, the gripper's command and the wrist's
        // turn to ±1.
        &[(-1.0, 1.0); 5]
    }

    fn action(&self) -> Vec<f32> {
        // As the OSC applies it: scripted leaves command the whole error, the OSC clamps. The
        // wrist's turn is what is left of the yaw asked for, in full turns of this period.
        let c = self.command();
        let d = |x: f64| x.clamp(-1.0, 1.0) as f32;
        let dyaw = (self.osc.yaw() - self.osc.yaw_now()) / self.max_yaw_step();
        vec![
            d(c.delta[0]),
            d(c.delta[1]),
            d(c.delta[2]),
            d(c.grip),
            d(dyaw),
        ]
    }

    fn act(&mut self, a: &[f32]) {
        let d = |i: usize| f64::from(a[i]).clamp(-1.0, 1.0);
        self.set_command(ArmCommand {
            delta: [d(0), d(1), d(2)],
            grip: d(3),
        });
        if a.len() > Self::default_action_width() {
            // Turns the yaw goal by that share of the most it can turn in a period: what a
            // scripted leaf's yaw asked for does through the OSC's rate limit.
            let yaw = self.osc.yaw_now() + d(4) * self.max_yaw_step();
            self.osc.set_yaw(yaw);
        }
    }

    fn refuse_action(&mut self) {
        self.actions_refused += 1;
    }

    fn actions_refused(&self) -> u64 {
        self.actions_refused
    }
}

/// An observation of the air-hockey scene (table frame, m and m/s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum HockeyFeature {
    /// `puck_position`.
    PuckPosition,
    /// `puck_velocity`.
    PuckVelocity,
    /// `mallet_position`, measured.
    MalletPosition,
    /// `mallet_velocity`, measured.
    MalletVelocity,
    /// `mallet_reference`: the last commanded position and velocity (4).
    MalletReference,
    /// `joint_positions`: the three joints, rad.
    JointPositions,
    /// `joint_velocities`: the three joints, rad/s.
    JointVelocities,
    /// `puck_at_x<X>` (`puck_at_x-0.6`): where and when the puck, as the scene's puck model
    /// predicts it from the observed state, first reaches x ≤ X (y, vx, vy, t in s); if it does
    /// not within 3 s or before it leaves for the opponent's end, its y and velocity now and
    /// t = 3. The bounces off the rims folded in, as the scripted leaves' own prediction.
    PuckAtX(f64),
    /// `mallet_to_puck_line`: the last commanded mallet position in the frame of the puck's
    /// motion: along it (m, positive ahead of the puck) and across it (m, positive to the
    /// left). A frictionless contact keeps the puck's speed across the line of centres, so a
    /// catch that stops the puck must meet it with `across` within millimetres of 0. A puck
    /// slower than 5 cm/s has no line: the distance to it and 0.
    MalletToPuckLine,
}

/// How far ahead `puck_at_x` looks, s, and its step.
const CROSSING_HORIZON_S: f64 = 3.0;
const CROSSING_STEP_S: f64 = 0.002;

const HOCKEY_FEATURES: [&str; 8] = [
    "puck_position",
    "puck_velocity",
    "mallet_position",
    "mallet_velocity",
    "mallet_reference",
    "joint_positions",
    "joint_velocities",
    "mallet_to_puck_line",
];

impl PolicyScene for HockeyEnv {
    type Feature = HockeyFeature;
    type Command = crate::task::HockeyCommand;

    fn command_state(&self) -> crate::task::HockeyCommand {
        self.command_state()
    }

    fn restore_command(&mut self, c: &crate::task::HockeyCommand) {
        self.restore_command(c);
    }

    fn shadow_command(&self, _own: &crate::task::HockeyCommand) -> crate::task::HockeyCommand {
        // The scripted hockey leaves plan from the reference last commanded: in shadow they
        // plan from the learner's, so a label is the expert's way on from where the learner
        // took the mallet (a correction), not the next point of the expert's own path.
        self.command_state()
    }

    fn feature(name: &str) -> Result<(HockeyFeature, Vec<String>), FeatureError> {
        use HockeyFeature::*;
        let f = match name {
            "puck_position" => PuckPosition,
            "puck_velocity" => PuckVelocity,
            "mallet_position" => MalletPosition,
            "mallet_velocity" => MalletVelocity,
            "mallet_reference" => MalletReference,
            "joint_positions" => JointPositions,
            "joint_velocities" => JointVelocities,
            "mallet_to_puck_line" => MalletToPuckLine,
            _ if name.starts_with("puck_at_x") => {
                let x = &name["puck_at_x".len()..];
                match x.parse::<f64>() {
                    Ok(x) if x.is_finite() => PuckAtX(x),
                    _ => {
                        return Err(FeatureError::Line(name.to_owned()));
                    }
                }
            }
            _ => {
                return Err(FeatureError::Unknown {
                    name: name.to_owned(),
                    scene: "air-hockey",
                    known: format!("{}, puck_at_x<X>", HOCKEY_FEATURES.join(", ")),
                });
            }
        };
        let comps = match f {
            MalletReference => ["x", "y", "vx", "vy"]
                .iter()
                .map(|c| format!("{name}.{c}"))
                .collect(),
            JointPositions | JointVelocities => indexed(name, 3),
            MalletToPuckLine => vec![format!("{name}.along"), format!("{name}.across")],
            PuckAtX(_) => ["y", "vx", "vy", "t"]
                .iter()
                .map(|c| format!("{name}.{c}"))
                .collect(),
            _ => vec![format!("{name}.x"), format!("{name}.y")],
        };
        Ok((f, comps))
    }

    fn observe(&self, f: &HockeyFeature, out: &mut Vec<f32>) -> Result<(), FeatureError> {
        use HockeyFeature::*;
        let v2 =
            |out: &mut Vec<f32>, v: nalgebra::Vector2<f64>| out.extend([v.x as f32, v.y as f32]);
        match f {
            PuckPosition => v2(out, self.puck_position()),
            PuckVelocity => v2(out, self.puck_velocity()),
            MalletPosition => v2(out, self.mallet_position()),
            MalletVelocity => v2(out, self.mallet_velocity()),
            MalletReference => {
                let (p, v) = self.mallet_reference();
                v2(out, p);
                v2(out, v);
            }
            JointPositions | JointVelocities => {
                let (q, qd) = self.joints();
                let v = if *f == JointPositions { q } else { qd };
                out.extend(v.iter().map(|&x| x as f32));
            }
            MalletToPuckLine => {
                let (p, v) = self.puck_estimate();
                let off = self.mallet_reference().0 - p;
                let speed = v.norm();
                let (along, across) = if speed < 0.05 {
                    (off.norm(), 0.0)
                } else {
                    let d = v / speed;
                    (d.dot(&off), d.x * off.y - d.y * off.x)
                };
                out.extend([along as f32, across as f32]);
            }
            PuckAtX(line) => {
                let (p, v) = self.puck_estimate();
                let path = self
                    .puck_model()
                    .predict(p, v, CROSSING_STEP_S, CROSSING_HORIZON_S);
                let s = path
                    .iter()
                    .take_while(|s| !(s.p.x > 0.0 && s.v.x > 0.0 && s.t > 0.0))
                    .find(|s| s.p.x <= *line);
                let (y, u, t) = s.map_or((p.y, v, CROSSING_HORIZON_S), |s| (s.p.y, s.v, s.t));
                out.extend([y as f32, u.x as f32, u.y as f32, t as f32]);
            }
        }
        Ok(())
    }

    fn recorded_features(&self) -> Vec<String> {
        // The defaults, and the puck's crossing of the scripted defend's catch line.
        HOCKEY_FEATURES
            .iter()
            .map(|s| s.to_string())
            .chain(std::iter::once("puck_at_x-0.6".to_owned()))
            .collect()
    }

    fn action_names() -> &'static [&'static str] {
        &["x", "y", "vx", "vy"]
    }

    fn action_bounds() -> &'static [(f32, f32)] {
        // The table is 1.948 × 1.038 m; the fastest mallet moves at about 3 m/s.
        &[(-1.2, 1.2), (-0.7, 0.7), (-8.0, 8.0), (-8.0, 8.0)]
    }

    fn action(&self) -> Vec<f32> {
        let (p, v) = self.mallet_reference();
        vec![p.x as f32, p.y as f32, v.x as f32, v.y as f32]
    }

    fn act(&mut self, a: &[f32]) {
        let f = |i: usize| f64::from(a[i]);
        self.command_mallet(
            nalgebra::Vector2::new(f(0), f(1)),
            nalgebra::Vector2::new(f(2), f(3)),
        );
    }

    fn refuse_action(&mut self) {
        self.actions_refused += 1;
    }

    fn actions_refused(&self) -> u64 {
        self.actions_refused
    }
}

/// Why the guard refused an action.
#[derive(Clone, Debug, PartialEq)]
pub enum GuardTrip {
    /// Component `index` is NaN or infinite.
    NotFinite {
        /// Which component.
        index: usize,
    },
    /// Component `index` is outside its bounds.
    OutOfRange {
        /// Which component.
        index: usize,
        /// Its value.
        value: f32,
    },
}

/// Checks an action before it reaches the controller: every component finite and within its
/// bounds.
pub fn guard(a: &[f32], bounds: &[(f32, f32)]) -> Result<(), GuardTrip> {
    for (index, (&x, &(lo, hi))) in a.iter().zip(bounds).enumerate() {
        if !x.is_finite() {
            return Err(GuardTrip::NotFinite { index });
        }
        if x < lo || x > hi {
            return Err(GuardTrip::OutOfRange { index, value: x });
        }
    }
    Ok(())
}
