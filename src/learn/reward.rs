//! Rewards for training a leaf in its tree (`arbor.make_env`): the goal (sparse), seed 001's
//! shaped stacking reward (its section 3.1.1) and seed 002's hit reward with its constraint
//! penalty. Each is read off the true state, as the referee sees it, never the noisy sensor.
//!
//! A reward is written as a value of a state, `value(s)`; the reward of the step from `s` to
//! `s'` is `value(s')`, except for the hit reward, which the paper writes over both states:
//! `value(s) + value(s') + C`, with `C` = −9000 if a constraint was violated during the step
//! (at any physics step of it: every step spent in violation is penalised, not only the first).

use crate::task::Scene;

/// Why a reward cannot be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RewardError {
    /// A name that is none of the rewards.
    #[error(
        "reward `{0}` is not one of: goal, stack, stack:OBJECT:ON, stack:OBJECT:ON:C1, hit, serves"
    )]
    Unknown(String),
    /// A stack reward's steepness that is not a positive number.
    #[error("reward `{reward}`: the reach steepness `{c}` is not a number above 0")]
    Steepness {
        /// The reward as written.
        reward: String,
        /// The steepness as written.
        c: String,
    },
    /// A reward of another scene.
    #[error("the {reward} reward is {scene}")]
    Scene {
        /// The reward.
        reward: &'static str,
        /// Whose it is.
        scene: &'static str,
    },
    /// A stack reward naming an object the scene does not have.
    #[error("the stack reward's `{0}` is not an object of the scene")]
    NoObject(String),
}

/// A reward, as `make_env(reward=…)` names it.
#[derive(Clone, Debug, PartialEq)]
pub enum Reward {
    /// 1 while the scene's goal holds (at the end: the referee's verdict), else 0.
    Goal,
    /// Seed 001 §3.1.1: max(r_reach, r_lift, r_stack, r_dist) for `object` onto `on`.
    Stack {
        /// The brick picked (cubeA).
        object: String,
        /// The brick it goes on (cubeB).
        on: String,
        /// c1, the reach term's steepness: seed 001's 1.2 unless the reward names another
        /// (robosuite's own Stack reward uses 10).
        reach_c: f64,
    },
    /// Seed 002: the mallet's x ahead of the puck's at both ends of the step, −9000 for a
    /// violated constraint.
    Hit,
    /// Air-hockey play: +1 for each serve scored and −1 for each conceded in the step (the
    /// change of scored − conceded), so an episode's return is its score.
    Serves,
}

/// Seed 001's shaping constants: c1 for reaching, c2 for aligning, c3 for the distance term.
pub const STACK_C: [f64; 3] = [1.2, 1.0, 10.0];

/// Seed 002's constraint penalty.
pub const HIT_PENALTY: f64 = -9000.0;

/// Height the picked brick's bottom must clear above the table to count as lifted (robosuite's
/// Stack: 4 cm).
pub const LIFT_M: f64 = 0.04;

impl Reward {
    /// Parses `goal`, `stack` (cubeA onto cubeB), `stack:OBJECT:ON`, `stack:OBJECT:ON:C1`,
    /// `hit` or `serves`.
    pub fn parse(s: &str) -> Result<Reward, RewardError> {
        let parts: Vec<&str> = s.split(':').collect();
        let stack = |a: &str, b: &str, reach_c: f64| Reward::Stack {
            object: a.into(),
            on: b.into(),
            reach_c,
        };
        let [c1, _, _] = STACK_C;
        match parts.as_slice() {
            ["goal"] => Ok(Reward::Goal),
            ["hit"] => Ok(Reward::Hit),
            ["serves"] => Ok(Reward::Serves),
            ["stack"] => Ok(stack("cubeA", "cubeB", c1)),
            ["stack", a, b] if !a.is_empty() && !b.is_empty() => Ok(stack(a, b, c1)),
            ["stack", a, b, c] if !a.is_empty() && !b.is_empty() => match c.parse::<f64>() {
                Ok(c) if c.is_finite() && c > 0.0 => Ok(stack(a, b, c)),
                _ => Err(RewardError::Steepness {
                    reward: s.to_owned(),
                    c: c.to_string(),
                }),
            },
            _ => Err(RewardError::Unknown(s.to_owned())),
        }
    }

    /// The hit reward sums both ends of a step.
    pub fn over_both_states(&self) -> bool {
        *self == Reward::Hit
    }

    /// The serves reward pays the change of its value over a step.
    pub fn pays_increments(&self) -> bool {
        *self == Reward::Serves
    }
}

/// A scene a reward can be read off.
pub trait RewardScene: Scene {
    /// The scene's goal holds now (true state).
    fn goal_holds(&self) -> bool;

    /// The reward's value of the state now; an error if the reward does not fit the scene.
    fn reward_value(&self, r: &Reward) -> Result<f64, RewardError>;

    /// Constraint checks failed so far (each physics step counts one per kind violated): a step
    /// during which it grew was a step in violation (seed 002's C). None by default.
    fn violating_checks(&self) -> u64 {
        0
    }
}

/// Seed 001's shaping of a distance `x` with steepness `c`: 1 at 0, falling towards 0.
pub fn shaped(x: f64, c: f64) -> f64 {
    1.0 - (c * x).tanh()
}
