//! arbor's episode protocol over ROS 2: JSON in `std_msgs/String`, so `ros2 topic echo` reads it.

use serde::{Deserialize, Serialize};

/// The tree's blackboard strings, for a reset request: what a goal may name.
pub(super) fn blackboard_strings(
    plan: &crate::bt::Plan,
) -> std::collections::BTreeMap<String, String> {
    (plan.slots.iter())
        .filter_map(|s| Some((s.name.clone(), plan.blackboard_string(&s.name)?)))
        .collect()
}

/// Controller to robot, on the `episode` topic.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EpisodeRequest {
    /// Start episode `index` of a run of seed `seed` (the robot builds its scene of that
    /// episode); `ticks_reported`: the controller publishes a [`TickReport`] before each
    /// command, and the robot waits for it.
    Reset {
        /// The episode's index in the run.
        index: usize,
        /// The run's seed.
        seed: u64,
        /// Tick reports come before each command.
        ticks_reported: bool,
        /// The tree's blackboard strings a scene's goal may name (`on_top: {object:
        /// "{source}"}`), which the robot's referee resolves it with.
        #[serde(default)]
        blackboard: std::collections::BTreeMap<String, String>,
    },
    /// The controller is done: the robot stops serving.
    Stop,
}

/// Controller to robot, on the `tree_state` topic, each tick before its command.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TickReport {
    /// The episode's index.
    pub episode: usize,
    /// The control period ticked.
    pub tick: u64,
    /// The root's status after the tick (`RUNNING`, `SUCCESS`, `FAILURE`).
    pub status: String,
    /// The status changes of the tick: node path, from, to.
    pub changes: Vec<(String, String, String)>,
}

/// Robot to controller, on the `verdict` topic, when an episode is over.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct VerdictMsg {
    /// The episode's index.
    pub episode: usize,
    /// The referee's verdict.
    pub success: bool,
    /// What it checked.
    pub detail: String,
    /// Why it failed.
    pub failed: Option<String>,
    /// Constraint kinds violated.
    pub violations: Vec<String>,
    /// How each serve ended (air hockey: `scored`, `conceded`, `stopped`, `other`).
    #[serde(default)]
    pub serves: Vec<String>,
    /// Control periods stepped.
    pub ticks: u64,
    /// Commands the robot refused (wrong joints, not finite).
    pub commands_refused: u64,
    /// Why the robot refused the episode before it began (its scene did not build for the
    /// request: a goal naming a blackboard string the reset did not carry); nothing ran.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub refused: Option<String>,
}

impl VerdictMsg {
    /// The verdict of episode `index`, refused before it began, for `why`.
    pub fn refusal(index: usize, why: &str) -> Self {
        VerdictMsg {
            episode: index,
            success: false,
            detail: format!("refused: {why}"),
            failed: Some(why.to_owned()),
            violations: Vec::new(),
            serves: Vec::new(),
            ticks: 0,
            commands_refused: 0,
            refused: Some(why.to_owned()),
        }
    }
}
