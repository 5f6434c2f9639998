//! The rewards read off the air-hockey table's true state: the goal and seed 002's hit reward.

use crate::learn::{Reward, RewardError, RewardScene};
use crate::task::HockeyEnv;

impl RewardScene for HockeyEnv {
    fn goal_holds(&self) -> bool {
        self.success()
    }

    fn violating_checks(&self) -> u64 {
        self.violation_steps().iter().sum()
    }

    fn reward_value(&self, r: &Reward) -> Result<f64, RewardError> {
        match r {
            Reward::Goal => Ok(f64::from(u8::from(self.goal_holds()))),
            Reward::Hit => Ok(self.mallet_position().x - self.true_puck_position().x),
            Reward::Stack { .. } => Err(RewardError::Scene {
                reward: "stack",
                scene: "an arm scene's",
            }),
        }
    }
}
