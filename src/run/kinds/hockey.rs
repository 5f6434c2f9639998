//! The air-hockey kind: the Air Hockey Challenge's planar 3-DoF arm (`scenes/hockey.yaml`) or
//! its 7-DoF iiwa14 (`scenes/iiwa_hockey.yaml`) at its table. Its scene is `task::HockeyConfig`, its leaves `skills::hockey`.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::SceneKind;
use crate::bt::{LoadErrors, Plan, Registry};
use crate::robot::Model;
use crate::run::world::WorldDoc;
use crate::skills::HockeyLayout;
use crate::task::{HockeyConfig, HockeyEnv};

/// The air-hockey table (`kind: hockey`; trees write `task: hockey`).
pub struct HockeyKind;

impl SceneKind for HockeyKind {
    const NAME: &'static str = "hockey";
    const TASKS: &'static [&'static str] = &["hockey"];
    type Env = HockeyEnv;

    fn registry(layout: &HockeyLayout) -> Registry<HockeyEnv> {
        crate::skills::hockey_registry_for(layout)
    }

    fn layout(config: &HockeyConfig, _: &Model) -> HockeyLayout {
        // The arm's joints, as many as its start `q0` (checked against the URDF when read).
        HockeyLayout {
            joints: config.q0.len(),
        }
    }

    fn default_scene() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/hockey.yaml")
    }

    fn read(
        plan: &Plan,
        default: Option<&Path>,
        overrides: &[String],
        _alone: bool,
    ) -> Result<(HockeyConfig, Arc<Model>), LoadErrors> {
        let mut doc = WorldDoc::read_kind(plan, Some(Self::NAME), default, overrides)?;
        doc.resolve_path("robot");
        let config: HockeyConfig = doc.parse()?;
        config.check().map_err(|e| doc.field_errors(e))?;
        doc.check_rate(plan, config.control_hz)?;
        let model = config.load_model(Path::new("")).map_err(|e| {
            LoadErrors(vec![doc.error("robot", &format!("loading the robot: {e}"))])
        })?;
        config
            .check_robot(&model)
            .map_err(|e| doc.field_errors(e))?;
        Ok((config, model))
    }
}
