//! The air-hockey table over ROS 2: arbor's own table served as a robot (the encoders, the
//! puck's pose on `/tf`, the arm taking the challenge's joint reference).

use std::path::Path;
use std::sync::Arc;

use nalgebra::Isometry3;

use super::command::Drive;
use super::serve::Served;
use crate::bt::LoadErrors;
use crate::robot::Model;
use crate::ros2::Ros2Settings;
use crate::run::kinds::{HockeyKind, Kind, KindOf};
use crate::task::{HockeyEnv, HockeyView};

impl Served for HockeyEnv {
    fn read(
        scene: &Path,
        overrides: &[String],
    ) -> Result<(Self::Config, Arc<Model>, Ros2Settings, Drive), LoadErrors> {
        let (mut config, model) = super::read_scene::<HockeyKind>(
            &KindOf::<HockeyKind>::new() as &dyn Kind,
            scene,
            overrides,
        )?;
        // Served, the table is arbor's own: what the file says of an outside world is the
        // controller's.
        config.outside = None;
        let settings = config.ros2.clone().unwrap_or_default();
        Ok((config, model, settings, Drive::JointReference))
    }

    fn joint_names(&self, model: &Model) -> Vec<String> {
        model.bodies.iter().map(|b| b.joint.clone()).collect()
    }

    fn encoders(&self) -> (Vec<f64>, Vec<f64>) {
        HockeyView::joints(self)
    }

    fn serves(&self) -> Vec<String> {
        let outcome = crate::task::Scene::outcome(self);
        outcome.serves.iter().map(|s| s.name().to_owned()).collect()
    }

    fn poses(&self) -> Vec<(String, Isometry3<f64>)> {
        vec![("puck".to_owned(), self.true_puck_pose())]
    }

    fn joint_reference(&mut self, q: &[f64], qd: &[f64]) -> bool {
        q.len() == self.config().q0.len() && self.set_joint_command(q, qd)
    }
}
