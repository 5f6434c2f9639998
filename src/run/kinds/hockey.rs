//! The air-hockey kind: the Air Hockey Challenge's planar 3-DoF arm at its table
//! (`scenes/hockey.yaml`). Its scene is `task::HockeyConfig`, its leaves `skills::hockey`.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::SceneKind;
use crate::bt::{LoadErrors, Plan, Registry};
use crate::robot::Model;
use crate::run::world::WorldDoc;
use crate::task::{HockeyConfig, HockeyEnv};

/// The air-hockey table (`kind: hockey`; trees write `task: hockey`).
pub struct HockeyKind;

impl SceneKind for HockeyKind {
    const NAME: &'static str = "hockey";
    const TASKS: &'static [&'static str] = &["hockey"];
    type Env = HockeyEnv;

    fn registry(_: &()) -> Registry<HockeyEnv> {
        crate::skills::hockey_registry()
    }

    fn layout(_: &HockeyConfig, _: &Model) {}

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
