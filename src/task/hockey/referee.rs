//! The air-hockey referee: the challenge's constraint accounting (joint positions and
//! velocities inside 95 % of their limits, the mallet inside the table) and each serve's
//! outcome (scored, conceded, stopped in the own half, other), and the task's success.

use nalgebra::Vector3;

use super::{HockeyEnv, HockeyTask};

/// The constraint kinds the challenge counts, in report order: the last (the elbow and the wrist
/// above the table) only for an arm moving in space, as the challenge counts it only for the
/// 7-DoF arm.
pub const VIOLATION_KINDS: [&str; 4] = [
    "joint_position",
    "joint_velocity",
    "ee_position",
    "link_position",
];

/// How a served puck ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ServeOutcome {
    /// In the opponent's goal.
    Scored,
    /// In the own goal.
    Conceded,
    /// Stopped in the own half by the defend rule (prepare: within its width, too).
    Stopped,
    /// Anything else (out, stuck, time).
    Other,
}

impl ServeOutcome {
    /// The name a report gives it.
    pub fn name(self) -> &'static str {
        match self {
            ServeOutcome::Scored => "scored",
            ServeOutcome::Conceded => "conceded",
            ServeOutcome::Stopped => "stopped",
            ServeOutcome::Other => "other",
        }
    }
}

/// What an air-hockey episode tells beside success: the constraint kinds it violated and how
/// each served puck ended.
#[derive(Clone, Debug, PartialEq)]
pub struct HockeyOutcome {
    /// The constraint kinds violated, in [`VIOLATION_KINDS`] order.
    pub violations: Vec<&'static str>,
    /// Each serve's end, in order.
    pub serves: Vec<ServeOutcome>,
    /// The kinds the scene counts (a planar arm's, or all four).
    pub counted: &'static [&'static str],
}

impl crate::task::Outcome for HockeyOutcome {
    /// Per constraint kind the episodes that violated it, the violating episodes with their
    /// kinds, and the serves' ends counted over the run.
    fn report(episodes: &[(usize, &Self)]) -> serde_json::Map<String, serde_json::Value> {
        use serde_json::json;
        // The kinds every episode's scene counts (one scene per run).
        let counted = episodes
            .first()
            .map_or(&VIOLATION_KINDS[..3], |(_, o)| o.counted);
        let violations: std::collections::BTreeMap<&str, usize> = counted
            .iter()
            .map(|k| {
                (
                    *k,
                    episodes
                        .iter()
                        .filter(|(_, o)| o.violations.contains(k))
                        .count(),
                )
            })
            .collect();
        let mut serves: std::collections::BTreeMap<&str, usize> = [
            ServeOutcome::Scored,
            ServeOutcome::Conceded,
            ServeOutcome::Stopped,
            ServeOutcome::Other,
        ]
        .into_iter()
        .map(|o| (o.name(), 0))
        .collect();
        for o in episodes.iter().flat_map(|(_, o)| &o.serves) {
            *serves.entry(o.name()).or_default() += 1;
        }
        let violating: Vec<_> = episodes
            .iter()
            .filter(|(_, o)| !o.violations.is_empty())
            .map(|(i, o)| json!({"episode": i, "kinds": o.violations}))
            .collect();
        let mut m = serde_json::Map::new();
        m.insert("violations".into(), json!(violations));
        m.insert("violating_episodes".into(), json!(violating));
        m.insert("serves".into(), json!(serves));
        m
    }

    fn violations(&self) -> &[&'static str] {
        &self.violations
    }
}

impl Default for HockeyOutcome {
    fn default() -> Self {
        HockeyOutcome {
            violations: Vec::new(),
            serves: Vec::new(),
            counted: &VIOLATION_KINDS[..3],
        }
    }
}

impl HockeyEnv {
    /// The constraint kinds this scene counts.
    pub fn counted_kinds(&self) -> &'static [&'static str] {
        self.config.counted_kinds()
    }

    /// The challenge's constraints on the measured joints (`constraints.py`): joint positions
    /// and velocities within 95 % of their limits; the mallet frame inside the table and at its
    /// height; for an arm in space, the link frames (elbow, wrist) above their height.
    pub(super) fn check_constraints(&mut self) {
        let s = self.world.robot_state(self.robot);
        // The challenge counts the velocity it observes: filtered, where its arm filters it.
        let qd = if self.arm.pd.gains().velocity_filter < 1.0 {
            self.arm.pd.filtered_velocity()
        } else {
            &s.qd
        };
        let mut now = [false; 4];
        for (i, b) in self.arm.model.bodies.iter().enumerate() {
            let mid = 0.5 * (b.limits.lower + b.limits.upper);
            let half = 0.5 * (b.limits.upper - b.limits.lower);
            now[0] |= (s.q[i] - mid).abs() > 0.95 * half;
            now[1] |= qd[i].abs() > 0.95 * b.limits.velocity;
        }
        let m = self.mallet_pose(&s.q);
        let lx = self.config.table_size[0] / 2.0;
        let x_min = -lx + self.config.mallet_radius;
        let y_max = self.config.table_size[1] / 2.0 - self.config.mallet_radius;
        let (height, tolerance) = self
            .config
            .spatial
            .as_ref()
            .map_or((0.0, 0.02), |sp| (sp.height_m, sp.height_tolerance_m));
        now[2] = m.x < x_min || m.y.abs() > y_max || (m.z - height).abs() > tolerance;
        if let Some(sp) = &self.config.spatial {
            let poses = self.arm.model.forward(&self.arm.base, &s.q);
            now[3] = sp.links.iter().any(|l| {
                self.arm.model.frame(l).is_some_and(|f| {
                    self.arm.model.frame_pose(&poses, f).translation.vector.z < sp.link_height_m
                })
            });
        }
        for (k, &now) in now.iter().enumerate() {
            if now {
                self.violated[k] = true;
                self.violation_steps[k] += 1;
            }
        }
    }

    /// Decides whether the current serve is over (the challenge's absorbing states) and, in
    /// `play`, serves the next puck after a pause.
    pub(super) fn referee(&mut self) {
        if self.ended {
            return;
        }
        if let Some(left) = self.pause {
            if left == 0 {
                self.serve();
            } else {
                self.pause = Some(left - 1);
            }
            return;
        }
        let p = self.true_puck_position();
        let v = self.true_puck_velocity();
        let (lx, ly) = (
            self.config.table_size[0] / 2.0,
            self.config.table_size[1] / 2.0,
        );
        let goal = self.config.goal_width / 2.0;
        let out = p.x.abs() > lx || p.y.abs() > ly;
        if p.x > 0.0 {
            self.crossed = true;
        }
        let elapsed = self.ticks - self.serve_tick;
        let slow = v.norm() < 0.1;
        let over = out
            || elapsed >= self.config.horizon
            || match self.config.task {
                // Back on the robot's side after crossing: the hit has failed.
                HockeyTask::Hit => p.x > 0.0 && v.x < 0.0,
                HockeyTask::Defend => (p.x > 0.0 && v.x > 0.0) || slow,
                // The challenge ends a prepare when the puck reaches the table's long axis.
                HockeyTask::Prepare => p.x > 0.0 || p.y.abs() < 0.01,
                // A stopped puck stays in play (the tree hits it) unless out of reach.
                HockeyTask::Play => p.x > 0.0 && slow,
            };
        let outcome = over.then(|| {
            if out && p.x > lx && p.y.abs() < goal {
                ServeOutcome::Scored
            } else if out && p.x < -lx && p.y.abs() < goal {
                ServeOutcome::Conceded
            } else if self.config.task == HockeyTask::Defend && self.stopped_in_own_half() {
                ServeOutcome::Stopped
            } else if self.config.task == HockeyTask::Prepare && self.prepared() {
                ServeOutcome::Stopped
            } else {
                ServeOutcome::Other
            }
        });
        if let Some(o) = outcome {
            self.outcomes.push(o);
            let more =
                self.config.task == HockeyTask::Play && self.outcomes.len() < self.config.serves;
            if more {
                // Park the puck out of play (beyond the opponent's end) during the pause.
                self.world.set_object_state(
                    self.puck,
                    &Vector3::new(lx + 1.0, 0.0, 0.01),
                    &Vector3::zeros(),
                    &Vector3::zeros(),
                );
                self.pause = Some(self.config.control_hz as u64);
            } else {
                self.ended = true;
            }
        }
    }

    fn stopped_in_own_half(&self) -> bool {
        let p = self.true_puck_position();
        let v = self.true_puck_velocity();
        -0.8 < p.x && p.x <= -0.2 && v.x < 0.1
    }

    /// The prepare task's goal: slow along x, in its x range and within its width.
    fn prepared(&self) -> bool {
        let p = self.true_puck_position();
        let v = self.true_puck_velocity();
        let pr = &self.config.prepare;
        pr.goal_x[0] < p.x && p.x <= pr.goal_x[1] && p.y.abs() < pr.goal_y && v.x < 0.1
    }

    /// True once the episode is over (every serve finished).
    pub fn ended(&self) -> bool {
        self.ended
    }

    /// True while a puck is in play (not between serves).
    pub fn puck_in_play(&self) -> bool {
        self.pause.is_none() && !self.ended
    }

    /// The outcome of every finished serve.
    pub fn outcomes(&self) -> &[ServeOutcome] {
        &self.outcomes
    }

    /// Whether each constraint kind was violated this episode ([`VIOLATION_KINDS`] order).
    pub fn violations(&self) -> [bool; 4] {
        self.violated
    }

    /// Control periods spent violating each kind.
    pub fn violation_steps(&self) -> [u64; 4] {
        self.violation_steps
    }

    /// Non-finite commands refused.
    pub fn commands_refused(&self) -> u64 {
        self.commands_refused
    }

    /// The task's success: hit — the (last) puck is in the opponent's goal; defend — it ended
    /// stopped in the own half; play — no serve conceded and at least one scored.
    pub fn success(&self) -> bool {
        match self.config.task {
            HockeyTask::Hit => self.outcomes.last() == Some(&ServeOutcome::Scored),
            HockeyTask::Defend | HockeyTask::Prepare => {
                self.outcomes.last() == Some(&ServeOutcome::Stopped)
            }
            HockeyTask::Play => {
                !self.outcomes.contains(&ServeOutcome::Conceded)
                    && self.outcomes.contains(&ServeOutcome::Scored)
            }
        }
    }
}
