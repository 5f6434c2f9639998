//! The scene kinds' worlds from outside: how an outside run opens, resets, observes and ends
//! a period in an arm world ([`ObservedArm`]) and a table ([`ObservedTable`]).

use std::path::Path;

use super::{OutsideError, OutsideWorld};
use crate::bt::{LoadErrors, Plan, Registry};
use crate::run::kinds::{ArmKind, HockeyKind, SceneKind};
use crate::run::loaded::file_error;
use crate::task::{
    ArmCommand, ArmView, HockeyOutcome, HockeyView, Observation, ObservationError, ObservedArm,
    ObservedTable, VIOLATION_KINDS,
};

impl OutsideWorld for ObservedArm {
    type Outcome = ();
    const KIND: &'static str = ArmKind::NAME;

    fn open(plan: &Plan, overrides: &[String]) -> Result<(Self, Registry<Self>), LoadErrors> {
        let (config, model) =
            ArmKind::read(plan, Some(&ArmKind::default_scene()), overrides, false)?;
        let mut registry = Registry::new();
        crate::skills::register_arm(&mut registry, &ArmKind::layout(&config, &model))
            .expect("arm leaves have distinct names");
        let arm = ObservedArm::new(&config, model).map_err(|e| no_outside(plan, e))?;
        Ok((arm, registry))
    }
    fn reset(&mut self, obs: &Observation) -> Result<(), ObservationError> {
        ObservedArm::reset(self, obs)
    }
    fn observe(&mut self, obs: &Observation) -> Result<(), ObservationError> {
        ObservedArm::observe(self, obs)
    }
    fn ros2(&self) -> Option<&crate::ros2::Ros2Settings> {
        ObservedArm::ros2(self)
    }
    fn displacement_of(&self, action: &[f64]) -> Option<([f64; 3], [f64; 3], f64)> {
        ObservedArm::displacement_of(self, action)
    }
    fn joint_torques(
        &mut self,
        obs: &Observation,
        dt_s: f64,
    ) -> Option<Result<Vec<f64>, ObservationError>> {
        (self.outside().command.level == crate::task::Level::Torque)
            .then(|| ObservedArm::torques(self, obs, dt_s))
    }
    fn grip_of(&self, action: &[f64]) -> Option<f64> {
        Some(ObservedArm::grip_of(self, action))
    }
    fn physics_dt_s(&self) -> f64 {
        ObservedArm::physics_dt_s(self)
    }
    fn finish_period(&mut self, running: bool) -> Vec<f64> {
        if !running {
            // A finished tree commands nothing more: the hand holds where it is.
            let c = self.command();
            self.set_command(ArmCommand {
                delta: [0.0; 3],
                ..c
            });
        }
        self.advance();
        self.action()
    }
    fn ticks(&self) -> u64 {
        ObservedArm::ticks(self)
    }
    fn period_s(&self) -> f64 {
        self.control_dt_s()
    }
    fn world_name(&self) -> &str {
        &self.outside().world
    }
    fn level_name(&self) -> &'static str {
        self.outside().command.level.name()
    }
    fn keys(&self) -> Vec<String> {
        self.outside().keys()
    }
    fn robot_name(&self) -> &str {
        Self::robot_name(self)
    }
    fn final_positions(&self) -> Vec<(String, [f64; 3])> {
        (self.object_names().into_iter())
            .filter_map(|n| self.object_position(&n).map(|p| (n, [p.x, p.y, p.z])))
            .collect()
    }
    fn refused_actions(&self) -> u64 {
        ArmView::refused_actions(self)
    }
    fn outcome(&self, violations: &[String]) -> Result<(), OutsideError> {
        match violations.first() {
            None => Ok(()),
            Some(v) => Err(OutsideError::UnknownConstraint {
                kind: v.clone(),
                world: "an arm world",
                known: "none".into(),
            }),
        }
    }
}

impl OutsideWorld for ObservedTable {
    type Outcome = HockeyOutcome;
    const KIND: &'static str = HockeyKind::NAME;

    fn open(plan: &Plan, overrides: &[String]) -> Result<(Self, Registry<Self>), LoadErrors> {
        let (config, model) =
            HockeyKind::read(plan, Some(&HockeyKind::default_scene()), overrides, false)?;
        let mut registry = Registry::new();
        crate::skills::register_hockey(&mut registry, &HockeyKind::layout(&config, &model))
            .expect("hockey leaves have distinct names");
        let table = ObservedTable::new(&config, model).map_err(|e| no_outside(plan, e))?;
        Ok((table, registry))
    }
    fn reset(&mut self, obs: &Observation) -> Result<(), ObservationError> {
        ObservedTable::reset(self, obs)
    }
    fn observe(&mut self, obs: &Observation) -> Result<(), ObservationError> {
        ObservedTable::observe(self, obs)
    }
    fn ros2(&self) -> Option<&crate::ros2::Ros2Settings> {
        ObservedTable::ros2(self)
    }
    fn finish_period(&mut self, _running: bool) -> Vec<f64> {
        // A finished tree commands nothing: the control layer brings the arm to rest.
        self.advance()
    }
    fn ticks(&self) -> u64 {
        ObservedTable::ticks(self)
    }
    fn period_s(&self) -> f64 {
        self.control_dt_s()
    }
    fn world_name(&self) -> &str {
        &self.outside().world
    }
    fn level_name(&self) -> &'static str {
        self.outside().command.level.name()
    }
    fn keys(&self) -> Vec<String> {
        self.outside().keys()
    }
    fn robot_name(&self) -> &str {
        Self::robot_name(self)
    }
    fn final_positions(&self) -> Vec<(String, [f64; 3])> {
        let p = self.observed_puck();
        vec![("puck".into(), [p.x, p.y, 0.0])]
    }
    fn refused_actions(&self) -> u64 {
        self.actions_refused
    }
    fn with_serves(outcome: &mut HockeyOutcome, serves: &[String]) -> Result<(), OutsideError> {
        use crate::task::ServeOutcome;
        let all = [
            ServeOutcome::Scored,
            ServeOutcome::Conceded,
            ServeOutcome::Stopped,
            ServeOutcome::Other,
        ];
        for s in serves {
            let o = (all.iter().find(|o| o.name() == s.as_str()))
                .ok_or_else(|| OutsideError::UnknownServe(s.clone()))?;
            outcome.serves.push(*o);
        }
        Ok(())
    }
    fn outcome(&self, violations: &[String]) -> Result<HockeyOutcome, OutsideError> {
        let mut kinds = Vec::new();
        for v in violations {
            match VIOLATION_KINDS.iter().find(|k| **k == v.as_str()) {
                Some(k) if !kinds.contains(k) => kinds.push(*k),
                Some(_) => {}
                None => {
                    return Err(OutsideError::UnknownConstraint {
                        kind: v.clone(),
                        world: "the table",
                        known: VIOLATION_KINDS.join(", "),
                    });
                }
            }
        }
        kinds.sort_by_key(|k| VIOLATION_KINDS.iter().position(|x| x == k));
        Ok(HockeyOutcome {
            violations: kinds,
            serves: Vec::new(),
            counted: self.config().counted_kinds(),
        })
    }
}

/// The scene file named no outside world (the error names the tree's `world:`).
fn no_outside(plan: &Plan, e: crate::task::TaskError) -> LoadErrors {
    let scene = plan
        .world
        .as_ref()
        .and_then(|w| w.get("scene"))
        .and_then(|s| s.as_str())
        .unwrap_or("the scene");
    file_error(
        Path::new(scene),
        format!(
            "{e}: the scene has no `outside:` section: say what the world's observations mean \
             and what command it takes (docs/worlds.md)"
        ),
    )
}
