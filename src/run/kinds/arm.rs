//! The arm kind: an arm (7 joints in the seeds') on a table with objects, fixtures and a goal (`scenes/stack.yaml`
//! and the scenes built on it). Its scene is `task::ArmScene`, its leaves `skills::arm`.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::SceneKind;
use crate::bt::{LoadError, LoadErrors, NameUse, Names, Plan, Registry};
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
        doc.check_rate(plan, scene.control_hz)?;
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

    fn check_names(scene: &ArmScene, uses: &[NameUse]) -> Result<(), LoadErrors> {
        let regions = scene.region_names();
        // A region is a place target too (`descend: {onto: mat}` sets down on its floor).
        let mut seen = scene.sighted_names();
        seen.extend(
            regions
                .iter()
                .filter(|r| !seen.contains(r))
                .cloned()
                .collect::<Vec<_>>(),
        );
        let errors: Vec<LoadError> = uses
            .iter()
            .filter_map(|u| {
                let (known, what) = match u.what {
                    Names::Object => (&seen, "an object, fixture or region"),
                    Names::Region => (&regions, "a region"),
                };
                if known.contains(&u.name) {
                    return None;
                }
                let given = match &u.key {
                    Some(k) => format!("`{}` (from the blackboard's `{k}`)", u.port),
                    None => format!("`{}`", u.port),
                };
                let hint = crate::util::suggest(&u.name, known.iter().map(String::as_str))
                    .map(|s| format!("; did you mean `{s}`?"))
                    .unwrap_or_default();
                Some(LoadError {
                    location: u.location.clone(),
                    node_path: Some(u.node_path.clone()),
                    message: format!(
                        "{given}: `{}` is not {what} of the scene (it has {}){hint}",
                        u.name,
                        if known.is_empty() {
                            "none".to_owned()
                        } else {
                            known.join(", ")
                        }
                    ),
                })
            })
            .collect();
        if errors.is_empty() {
            Ok(())
        } else {
            Err(LoadErrors(errors))
        }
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
