//! The contract of what a learned leaf observes and commands ([`PolicyScene`]): named
//! observation features (parsed once at load into cheap evaluators) and the action vector with
//! the bounds the guard enforces. Each scene kind implements it with its leaves
//! (`skills/arm/features.rs`, `skills/hockey/features.rs`). Dataset recording writes the same features, so a recorded column and a
//! model's input are the same numbers by construction.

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
    /// A feature parsed for an arm of another joint count than this one's.
    #[error("`{feature}` was read {width} joints wide and this arm drives {joints}")]
    Width {
        /// The feature.
        feature: &'static str,
        /// The joints it was read for.
        width: usize,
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
pub trait PolicyScene: Sized + 'static {
    /// A parsed observation feature.
    type Feature: Clone + std::fmt::Debug + Send + Sync + 'static;
    /// What of a world shapes its features' widths (the arm's joint count); its default is the
    /// seeds' (a 7-joint arm).
    type Layout: Clone + std::fmt::Debug + Default + PartialEq + Send + Sync + 'static;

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

    /// Parses a feature name into its evaluator and its component names (`ee_to_cubeA.x`, …)
    /// in a world of `layout`; an error lists what the scene offers.
    fn feature(
        name: &str,
        layout: &Self::Layout,
    ) -> Result<(Self::Feature, Vec<String>), FeatureError>;

    /// This world's layout.
    fn layout(&self) -> Self::Layout;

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

/// The dataset layout of a scene's recordings: its recorded features (with `extra`) and action.
pub fn dataset_spec<S: PolicyScene>(
    scene: &S,
    extra: &[String],
    control_hz: f64,
    robot_type: &str,
) -> Result<crate::record::dataset::DatasetSpec, FeatureError> {
    let mut features = Vec::new();
    for name in recorded_features(scene, extra) {
        let (_, comps) = S::feature(&name, &scene.layout())?;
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

/// Parses every feature of a comma- or space-separated list in a world of `layout`, with the
/// components' names.
pub fn parse_features<S: PolicyScene>(
    list: &str,
    layout: &S::Layout,
) -> Result<(Vec<S::Feature>, Vec<String>), FeatureError> {
    let mut feats = Vec::new();
    let mut names = Vec::new();
    for n in list_items(list) {
        let (f, comps) = S::feature(n, layout)?;
        feats.push(f);
        names.extend(comps);
    }
    if feats.is_empty() {
        return Err(FeatureError::Empty);
    }
    Ok((feats, names))
}

/// `name.x`, `name.y`, `name.z`: a vector feature's components.
pub fn xyz(name: &str) -> Vec<String> {
    ["x", "y", "z"]
        .iter()
        .map(|c| format!("{name}.{c}"))
        .collect()
}

/// `name.0` … `name.{n-1}`: a joint vector's components.
pub fn indexed(name: &str, n: usize) -> Vec<String> {
    (0..n).map(|i| format!("{name}.{i}")).collect()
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
