//! The scene kinds a tree can run in, as one table. A kind is one unit: its name, the names a
//! tree's `task:` may give it, its environment type, its registry of leaves, its default scene,
//! and how its scene files are read and checked ([`SceneKind`]). Everything else in the runner
//! is generic over the scene contract, so adding a kind is its own files (its scene in `task/`,
//! its leaves, features, rewards and plots in `skills/`, its entry here) plus one line in
//! [`KINDS`].

use std::marker::PhantomData;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::bt::{Context, KindSpec, LoadErrors, ManualClock, Plan, Registry};
use crate::learn::{PolicyScene, RewardScene};
use crate::robot::Model;
use crate::task::Scene;

use super::loaded::{Loaded, Setup, file_error};
use super::plot::PlotScene;

mod arm;
mod hockey;

pub use arm::ArmKind;
pub use hockey::HockeyKind;

/// A scene kind, typed: what the runner needs to know of one.
pub trait SceneKind: Send + Sync + 'static {
    /// The kind's name, as a scene file's `kind:` writes it.
    const NAME: &'static str;
    /// What a tree's `task:` may write for it (its name first).
    const TASKS: &'static [&'static str];
    /// The environment an episode of it runs in.
    type Env: Scene + Context + PolicyScene + RewardScene + PlotScene;

    /// The registry of its leaves (with the engine's built-in nodes) for worlds of `layout`.
    fn registry(layout: &Layout<Self>) -> Registry<Self::Env>;

    /// The layout of its world `config` with robot `model` (the arm's joint count), which
    /// shapes its learned leaves' features.
    fn layout(config: &<Self::Env as Scene>::Config, model: &Model) -> Layout<Self>;

    /// The scene a tree of this kind runs in when its `world:` names none.
    fn default_scene() -> PathBuf;

    /// Reads and checks the scene `plan`'s world names (or `default`), with `overrides`, and
    /// loads and checks its robot; every error located at its field. `alone`: the scene is
    /// checked on its own, so what a tree would give it (the goal's blackboard keys) is left.
    fn read(
        plan: &Plan,
        default: Option<&Path>,
        overrides: &[String],
        alone: bool,
    ) -> Result<(<Self::Env as Scene>::Config, Arc<Model>), LoadErrors>;

    /// Checks the names of world things the tree's ports give (`prime: {above: cubeZ}`)
    /// against the scene `config`; a kind whose leaves name none has nothing to check.
    fn check_names(
        _config: &<Self::Env as Scene>::Config,
        _uses: &[crate::bt::NameUse],
    ) -> Result<(), LoadErrors> {
        Ok(())
    }
}

/// The layout of kind `K`'s worlds.
pub type Layout<K> = <<K as SceneKind>::Env as PolicyScene>::Layout;

/// The registry of kind `K` for the default layout (the seeds' robots): what checks a tree's
/// node kinds and ports before its world is read.
fn default_registry<K: SceneKind>() -> Registry<K::Env> {
    K::registry(&Default::default())
}

/// A kind as the table holds it: the same operations, with the types erased.
pub trait Kind: Sync {
    /// The kind's name.
    fn name(&self) -> &'static str;
    /// What a tree's `task:` may write for it.
    fn tasks(&self) -> &'static [&'static str];
    /// Every node kind its trees may use.
    fn manifest(&self) -> Vec<KindSpec>;
    /// Loads and checks a tree file against its registry (node kinds, ports, keys); a tree
    /// with no world is built once too. A scene kind's tree is built once when its world is
    /// loaded ([`Kind::load`]), where its learned leaves' widths are the robot's.
    fn plan(&self, file: &Path) -> Result<Plan, LoadErrors>;
    /// [`Kind::plan`] for a tree given as a string.
    fn plan_str(&self, name: &str, src: &str) -> Result<Plan, LoadErrors>;
    /// The tree as BehaviorTree.CPP XML.
    fn btcpp_xml(&self, plan: &Plan, flavor: crate::bt::export::XmlFlavor) -> String;
    /// A checked plan with its scene read (with `overrides`) and its robot loaded, and the
    /// tree built once against the registry of that world's layout (models loaded, every leaf
    /// checked).
    fn load(&self, plan: Plan, overrides: &[String]) -> Result<Loaded, LoadErrors>;
    /// Checks a scene file of this kind on its own (its goal's blackboard keys left for a tree).
    fn check_scene(&self, file: &Path) -> Result<(), LoadErrors>;
}

/// A tree file loaded and checked against `r`, and built once (models loaded, every leaf
/// checked).
fn checked_plan<C: Context + 'static>(r: &Registry<C>, file: &Path) -> Result<Plan, LoadErrors> {
    let plan = crate::bt::Loader::new(r).plan(file)?;
    plan.build(r)?;
    Ok(plan)
}

/// The table's entry for a [`SceneKind`].
pub struct KindOf<K>(PhantomData<K>);

impl<K> KindOf<K> {
    /// The entry.
    pub const fn new() -> Self {
        KindOf(PhantomData)
    }
}

impl<K: SceneKind> Kind for KindOf<K>
where
    <K::Env as Scene>::Trace: Send,
    <K::Env as PolicyScene>::Feature: Send,
{
    fn name(&self) -> &'static str {
        K::NAME
    }

    fn tasks(&self) -> &'static [&'static str] {
        K::TASKS
    }

    fn manifest(&self) -> Vec<KindSpec> {
        default_registry::<K>().kinds().cloned().collect()
    }

    fn plan(&self, file: &Path) -> Result<Plan, LoadErrors> {
        crate::bt::Loader::new(&default_registry::<K>()).plan(file)
    }

    fn plan_str(&self, name: &str, src: &str) -> Result<Plan, LoadErrors> {
        crate::bt::Loader::new(&default_registry::<K>()).plan_str(name, src)
    }

    fn btcpp_xml(&self, plan: &Plan, flavor: crate::bt::export::XmlFlavor) -> String {
        crate::bt::export::btcpp_xml(plan, &default_registry::<K>(), flavor)
    }

    fn load(&self, plan: Plan, overrides: &[String]) -> Result<Loaded, LoadErrors> {
        let (config, model) = K::read(&plan, Some(&K::default_scene()), overrides, false)?;
        let registry = K::registry(&K::layout(&config, &model));
        K::check_names(&config, &plan.names_used(&registry))?;
        plan.build(&registry)?;
        Ok(Loaded::new(Setup {
            plan,
            registry,
            config,
            model,
        }))
    }

    fn check_scene(&self, file: &Path) -> Result<(), LoadErrors> {
        // The check tree has no folder, so the scene's path stays as the user gave it.
        let src = format!(
            "version: 1\ntask: {}\nworld: {{ scene: {:?} }}\ntree:\n  always_success: {{}}\n",
            K::NAME,
            file.display().to_string()
        );
        let plan = self.plan_str("scene-check.yaml", &src)?;
        K::read(&plan, None, &[], true).map(|_| ())
    }
}

/// A tree with no `task:`: the engine alone, on a clock.
pub struct Clock;

impl Kind for Clock {
    fn name(&self) -> &'static str {
        "none"
    }

    fn tasks(&self) -> &'static [&'static str] {
        &["none"]
    }

    fn manifest(&self) -> Vec<KindSpec> {
        Registry::<ManualClock>::new().kinds().cloned().collect()
    }

    fn plan(&self, file: &Path) -> Result<Plan, LoadErrors> {
        checked_plan(&Registry::<ManualClock>::new(), file)
    }

    fn plan_str(&self, name: &str, src: &str) -> Result<Plan, LoadErrors> {
        crate::bt::Loader::new(&Registry::<ManualClock>::new()).plan_str(name, src)
    }

    fn btcpp_xml(&self, plan: &Plan, flavor: crate::bt::export::XmlFlavor) -> String {
        crate::bt::export::btcpp_xml(plan, &Registry::<ManualClock>::new(), flavor)
    }

    fn load(&self, plan: Plan, overrides: &[String]) -> Result<Loaded, LoadErrors> {
        if !overrides.is_empty() {
            return Err(file_error(
                &plan.file,
                "--world sets a scene's parameters; the tree has no `task:`".into(),
            ));
        }
        Ok(Loaded::clock(plan, Registry::new()))
    }

    fn check_scene(&self, file: &Path) -> Result<(), LoadErrors> {
        Err(file_error(
            file,
            "a tree without `task:` has no scene".into(),
        ))
    }
}

/// Every kind of this build: a new kind is one line here.
pub static KINDS: &[&dyn Kind] = &[
    &Clock,
    &KindOf::<arm::ArmKind>::new(),
    &KindOf::<hockey::HockeyKind>::new(),
];

/// The kind a tree's `task:` (or a scene's `kind:`) names; `None` is the engine alone.
pub fn kind_for(task: Option<&str>) -> Result<&'static dyn Kind, UnknownKind> {
    let task = task.unwrap_or("none");
    KINDS
        .iter()
        .copied()
        .find(|k| k.tasks().contains(&task) || k.name() == task)
        .ok_or_else(|| UnknownKind(task.to_owned()))
}

/// A `task:` (or `kind:`) that names no kind of this build.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("task `{0}` has no world in this build (available: {names})", names = kind_names())]
pub struct UnknownKind(pub String);

/// The kinds' names for messages: `none, arm (alias stack), hockey`.
pub fn kind_names() -> String {
    KINDS
        .iter()
        .map(|k| {
            let aliases: Vec<&str> = k
                .tasks()
                .iter()
                .copied()
                .filter(|t| *t != k.name())
                .collect();
            if aliases.is_empty() {
                k.name().to_owned()
            } else {
                format!("{} (alias {})", k.name(), aliases.join(", "))
            }
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// The kind a scene file names (`kind:`, or its base scene's), for a command given a scene
/// alone (`run-tree serve`).
pub fn scene_kind_of(scene: &Path) -> Result<&'static str, LoadErrors> {
    let mut path = scene.to_path_buf();
    for _ in 0..16 {
        let src = std::fs::read_to_string(&path)
            .map_err(|e| file_error(&path, format!("cannot read the scene file: {e}")))?;
        let value: serde_yaml::Value = serde_yaml::from_str(&src)
            .map_err(|e| file_error(&path, format!("not a YAML scene file: {e}")))?;
        if let Some(k) = value.get("kind").and_then(serde_yaml::Value::as_str) {
            return kind_for(Some(k))
                .map(|k| k.name())
                .map_err(|e| file_error(&path, format!("`kind`: {e}")));
        }
        match value.get("scene").and_then(serde_yaml::Value::as_str) {
            Some(base) => path = path.parent().unwrap_or(Path::new("")).join(base),
            None => {
                return Err(file_error(
                    &path,
                    format!("the scene names no `kind:` (one of: {})", kind_names()),
                ));
            }
        }
    }
    Err(file_error(
        scene,
        "its base scenes nest deeper than 16".into(),
    ))
}
