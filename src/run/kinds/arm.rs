//! The arm kind: an arm (7 joints in the seeds') on a table with objects, fixtures and a goal (`scenes/stack.yaml`
//! and the scenes built on it). Its scene is `task::ArmScene`, its leaves `skills::arm`.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::SceneKind;
use crate::bt::{LoadErrors, Plan, Registry};
use crate::robot::Model;
use crate::run::world::WorldDoc;
use crate::skills::ArmLayout;
use crate::task::{ArmEnv, ArmScene};

/// Arm scenes (`kind: arm`; trees write `task: stack` or `task: arm`).
pub struct ArmKind;

impl SceneKind for ArmKind {
    const NAME: &'static str = "arm";
    const TASKS: &'static [&'static str] = &["arm", "stack"];
    type Env = ArmEnv;

    fn registry(layout: &ArmLayout) -> Registry<ArmEnv> {
        crate::skills::arm_registry_for(layout)
    }

    fn layout(config: &ArmScene, _: &Model) -> ArmLayout {
        // The joints the OSC drives, each checked against the URDF when the scene was read.
        ArmLayout {
            arm_joints: config.robot.arm_joints.len(),
        }
    }

    fn default_scene() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/stack.yaml")
    }

    fn read(
        plan: &Plan,
        default: Option<&Path>,
        overrides: &[String],
        alone: bool,
    ) -> Result<(ArmScene, Arc<Model>), LoadErrors> {
        let (doc, mut scene) = read_doc(plan, default, overrides)?;
        if !alone && let Some(c) = &scene.goal.condition {
            let resolved = c
                .resolve(&|k| plan.blackboard_string(k))
                .map_err(|m| LoadErrors(vec![doc.error("goal.condition", &m.to_string())]))?;
            let mut check = crate::util::Checker::new("");
            scene.check_goal_names(&resolved, &mut check);
            check.finish().map_err(|e| doc.field_errors(e))?;
            scene.goal.condition = Some(resolved);
        }
        let model = scene.load_model().map_err(|e| {
            LoadErrors(vec![
                doc.error("robot.urdf", &format!("loading the robot: {e}")),
            ])
        })?;
        scene.check_robot(&model).map_err(|e| doc.field_errors(e))?;
        Ok((scene, model))
    }
}

/// Reads and checks the arm scene `plan`'s world names (or `default`), with the overrides; the
/// goal's blackboard keys are left unresolved. The document comes back for locating errors.
pub(crate) fn read_doc(
    plan: &Plan,
    default: Option<&Path>,
    overrides: &[String],
) -> Result<(WorldDoc, ArmScene), LoadErrors> {
    let mut doc = WorldDoc::read_kind(plan, Some(ArmKind::NAME), default, overrides)?;
    doc.resolve_path("robot/urdf");
    let scene: ArmScene = doc.parse()?;
    scene.check().map_err(|e| doc.field_errors(e))?;
    Ok((doc, scene))
}
