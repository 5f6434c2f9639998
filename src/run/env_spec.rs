//! What an agent's environment observes and commands, read from the tree: the `agent` leaves'
//! and `choose` nodes it fills must agree on one observation and one action (a slice of the
//! scene's action, or a choice among as many children).

use super::EpisodeError;
use crate::bt::{LoadErrors, Plan};
use crate::learn::{PolicyScene, parse_action, parse_features};

/// Why an environment cannot do what it was asked.
#[derive(Debug, thiserror::Error)]
pub enum EnvError {
    /// The tree or its world did not load.
    #[error("{0}")]
    Load(#[from] LoadErrors),
    /// The environment cannot be made from this tree, or a call came out of order.
    #[error("{0}")]
    Usage(String),
    /// The episode could not run, or panicked.
    #[error("episode: {0}")]
    Episode(#[from] EpisodeError),
}

/// What an environment observes and commands.
#[derive(Clone, Debug)]
pub struct EnvSpec {
    /// The task (`stack`, `hockey`).
    pub task: String,
    /// The observation's components, e.g. `ee_to_cubeB.x`.
    pub observation: Vec<String>,
    /// The action's components, e.g. `dx`.
    pub action: Vec<String>,
    /// Per action component, the command's range (the OSC saturates at ±1).
    pub action_range: Vec<(f32, f32)>,
    /// The agent fills `choose` nodes: its action is one number, the index of the child to run,
    /// among this many (a discrete action space).
    pub choices: Option<usize>,
    /// The `agent` leaves, by path.
    pub agents: Vec<String>,
    /// The control period, s.
    pub control_period_s: f64,
}

/// A usage error naming the tree's file.
pub(super) fn usage(plan: &Plan, m: String) -> EnvError {
    EnvError::Usage(format!("{}: {m}", plan.file.display()))
}

/// The spec of a tree's agent leaves: one observation and one action for all of them.
pub(super) fn spec_of<S: PolicyScene>(
    plan: &Plan,
    setup_period_s: f64,
    layout: &S::Layout,
) -> Result<(EnvSpec, Vec<S::Feature>), EnvError> {
    let agents: Vec<usize> = plan.agent_slots().collect();
    let Some(&first) = agents.first() else {
        return Err(usage(
            plan,
            "the tree has no `agent` leaf or `choose` node for the agent to fill (one with `observation:`)".into(),
        ));
    };
    // One agent fills every agent leaf and `choose` node: each must observe the same features
    // and command the same action (a choice among as many children, or the scene's action).
    let mut spec: Option<(Vec<String>, Vec<S::Feature>, Action)> = None;
    for &i in &agents {
        let node = &plan.nodes[i];
        let written = node.literal_str("observation").ok_or_else(|| {
            usage(
                plan,
                format!("{}: `observation` must be written in the file", node.path),
            )
        })?;
        let (features, names) =
            parse_features::<S>(written, layout).map_err(|m| usage(plan, m.to_string()))?;
        let action = if node.kind == crate::skills::choose::CHOOSE {
            Action::Choice(node.children.len())
        } else {
            Action::Scene(
                parse_action::<S>(node.literal_str("action").unwrap_or_default())
                    .map_err(|m| usage(plan, format!("{}: {m}", node.path)))?,
            )
        };
        match &spec {
            None => spec = Some((names, features, action)),
            Some((n, _, _)) if *n != names => {
                return Err(usage(
                    plan,
                    format!(
                        "the agent's nodes observe different features ({} has [{}], {} has [{}]); one agent needs one observation",
                        plan.nodes[first].path,
                        n.join(", "),
                        node.path,
                        names.join(", ")
                    ),
                ));
            }
            Some((_, _, a)) if *a != action => {
                return Err(usage(
                    plan,
                    format!(
                        "the agent's nodes command different actions ({} {}, {} {}); one agent needs one action",
                        plan.nodes[first].path,
                        a.describe(),
                        node.path,
                        action.describe()
                    ),
                ));
            }
            Some(_) => {}
        }
    }
    let (observation, features, action) = spec.expect("one agent at least");
    let (names, range, choices) = match action {
        Action::Scene(width) => (
            S::action_names()[..width]
                .iter()
                .map(|s| s.to_string())
                .collect(),
            S::action_range()[..width].to_vec(),
            None,
        ),
        Action::Choice(n) => (
            vec!["choice".to_owned()],
            vec![(0.0, (n - 1) as f32)],
            Some(n),
        ),
    };
    Ok((
        EnvSpec {
            task: plan.task.clone().unwrap_or_default(),
            observation,
            action: names,
            action_range: range,
            choices,
            agents: agents.iter().map(|&i| plan.nodes[i].path.clone()).collect(),
            control_period_s: setup_period_s,
        },
        features,
    ))
}

/// What an agent's node commands: the scene's action (its first components) or a choice.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Action {
    /// The first this many of the scene's action components (`agent` leaves).
    Scene(usize),
    /// The index of one of this many children (`choose` nodes).
    Choice(usize),
}

impl Action {
    fn describe(self) -> String {
        match self {
            Action::Scene(w) => format!("an action {w} wide"),
            Action::Choice(n) => format!("a choice among {n} children"),
        }
    }
}
