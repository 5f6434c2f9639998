//! The arm over ROS 2: arbor's own arm scene served as a task-space robot (the encoders, the
//! arm's joints then the fingers'; the movable objects' poses on `/tf`; a twist over each
//! period and a gripper command, executed by the scene's OSC).

use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Arc;

use nalgebra::{Isometry3, Vector3};

use super::command::Drive;
use super::serve::{BuildError, Served};
use crate::bt::LoadErrors;
use crate::robot::Model;
use crate::ros2::Ros2Settings;
use crate::run::kinds::{ArmKind, Kind, KindOf};
use crate::task::{ArmCommand, ArmEnv, ArmView, Level};

impl Served for ArmEnv {
    fn read(
        scene: &Path,
        overrides: &[String],
    ) -> Result<(Self::Config, Arc<Model>, Ros2Settings, Drive), LoadErrors> {
        let (mut config, model) =
            super::read_scene::<ArmKind>(&KindOf::<ArmKind>::new() as &dyn Kind, scene, overrides)?;
        // Served, the world is arbor's own: the `outside:` section is the controller's, and
        // its command level says what the robot takes.
        let drive = match config.outside.take().map(|o| o.command.level) {
            Some(Level::Torque) => Drive::Effort,
            _ => Drive::Twist,
        };
        let settings = config.ros2.clone().unwrap_or_default();
        Ok((config, model, settings, drive))
    }

    fn resolve(
        config: &Self::Config,
        blackboard: &BTreeMap<String, String>,
    ) -> Result<Option<Self::Config>, BuildError> {
        let Some(c) = &config.goal.condition else {
            return Ok(None);
        };
        let resolved =
            (c.resolve(&|k| blackboard.get(k).cloned())).map_err(BuildError::Unresolved)?;
        let mut check = crate::util::Checker::new("goal.condition");
        config.check_goal_names(&resolved, &mut check);
        check.finish().map_err(BuildError::Names)?;
        let mut config = config.clone();
        config.goal.condition = Some(resolved);
        Ok(Some(config))
    }

    fn joint_names(&self, model: &Model) -> Vec<String> {
        let (joints, _, _) = self.encoder_state();
        joints
            .iter()
            .map(|&i| model.bodies[i].joint.clone())
            .collect()
    }

    fn encoders(&self) -> (Vec<f64>, Vec<f64>) {
        let (_, q, qd) = self.encoder_state();
        (q, qd)
    }

    fn poses(&self) -> Vec<(String, Isometry3<f64>)> {
        self.true_object_poses()
    }

    fn drive_period(&mut self, grip: f64, drive: &mut crate::task::Drive<'_>) -> bool {
        self.set_command(ArmCommand {
            delta: [0.0; 3],
            grip,
        });
        self.step_driven(Some(drive));
        true
    }

    fn displacement(&mut self, d: [f64; 3], turn: [f64; 3], grip: f64) -> bool {
        let base = self.base_pose().rotation;
        let d = base * Vector3::from(d);
        let turn = base * Vector3::from(turn);
        self.command_displacement(&d, &turn, grip);
        true
    }
}
