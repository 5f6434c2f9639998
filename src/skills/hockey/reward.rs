//! The rewards read off the air-hockey table's true state: the goal, seed 002's hit reward and
//! the serves' score.

use crate::learn::{Reward, RewardError, RewardScene};
use crate::task::{HockeyEnv, HockeyTask, ServeOutcome};

impl RewardScene for HockeyEnv {
    fn goal_holds(&self) -> bool {
        // A play is judged on all its serves: a goal conceded later undoes an early success, so
        // its goal holds only once every serve has ended.
        let c = self.config();
        let over = c.task != HockeyTask::Play || self.outcomes().len() >= c.serves;
        over && self.success()
    }

    fn violating_checks(&self) -> u64 {
        self.violation_steps().iter().sum()
    }

    fn reward_value(&self, r: &Reward) -> Result<f64, RewardError> {
        match r {
            Reward::Goal => Ok(f64::from(u8::from(self.goal_holds()))),
            Reward::Hit => Ok(self.mallet_position().x - self.true_puck_position().x),
            Reward::Serves => {
                let count = |o: ServeOutcome| self.outcomes().iter().filter(|&&s| s == o).count();
                Ok(count(ServeOutcome::Scored) as f64 - count(ServeOutcome::Conceded) as f64)
            }
            Reward::Stack { .. } => Err(RewardError::Scene {
                reward: "stack",
                scene: "an arm scene's",
            }),
        }
    }
}
