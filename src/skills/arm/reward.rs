//! The rewards read off an arm scene's true state: the goal and seed 001's shaped stacking
//! reward.

use crate::learn::{LIFT_M, Reward, RewardError, RewardScene, STACK_C, shaped};
use crate::task::{ArmEnv, ArmView};

impl RewardScene for ArmEnv {
    fn goal_holds(&self) -> bool {
        self.truth().goal_holds()
    }

    fn reward_value(&self, r: &Reward) -> Result<f64, RewardError> {
        match r {
            Reward::Goal => Ok(f64::from(u8::from(self.goal_holds()))),
            Reward::Hit => Err(RewardError::Scene {
                reward: "hit",
                scene: "the air-hockey table's",
            }),
            Reward::Serves => Err(RewardError::Scene {
                reward: "serves",
                scene: "the air-hockey table's",
            }),
            Reward::Stack {
                object,
                on,
                reach_c,
            } => {
                let pose = |n: &str| {
                    self.truth()
                        .position(n)
                        .ok_or_else(|| RewardError::NoObject(n.to_owned()))
                };
                let (a, b) = (pose(object)?, pose(on)?);
                let half = self.object_half(object).unwrap_or([0.0; 3]);
                let grip = self.grip_position();
                let [_, c2, c3] = STACK_C;
                let c1 = *reach_c;
                let grasping = self.truth().holding(object);
                let r_reach =
                    0.25 * shaped((grip - a).norm(), c1) + if grasping { 0.25 } else { 0.0 };
                let lifted = a.z - half[2] > self.table_top_z() + LIFT_M;
                let r_lift = if lifted {
                    let d = (a.xy() - b.xy()).norm();
                    1.0 + 0.5 * shaped(d, c2)
                } else {
                    0.0
                };
                let r_stack = if self.truth().on_top(object, on) && !grasping {
                    2.0
                } else {
                    0.0
                };
                let r_dist =
                    0.01 * shaped((grip - a).norm(), c3) + 0.005 * shaped((grip - b).norm(), c3);
                Ok(r_reach.max(r_lift).max(r_stack).max(r_dist))
            }
        }
    }
}
