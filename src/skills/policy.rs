//! The `policy` leaf: a learned ONNX policy acting through the same command the scripted leaves
//! give. Each tick it assembles the declared observation, runs the model, passes the action
//! through the guard and commands it. The model is loaded once per registry, when the tree is
//! first built (`run-tree` builds one at load), and shared by every episode.
//!
//! | leaf | Success | Failure | Running |
//! | --- | --- | --- | --- |
//! | policy | — | the guard refused the action (NaN, infinite, out of range), the observation cannot be made, or the model failed | otherwise: it acts until a condition or decorator above it ends it |

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use crate::bt::{
    KindSpec, Leaf, LeafArgs, LeafContext, LeafError, Registry, RegistryError, Status,
};
use crate::learn::{
    OnnxPolicy, PolicyScene, PolicySession, guard, list_items, observe_all, parse_action,
    parse_features,
};

/// Models already loaded, by resolved path, observation width and action width.
pub(super) type Cache = Arc<Mutex<HashMap<(PathBuf, usize, usize), Arc<OnnxPolicy>>>>;

struct Policy<S: PolicyScene> {
    features: Arc<Vec<S::Feature>>,
    session: PolicySession,
    obs: Vec<f32>,
    align: Option<String>,
    path: String,
}

impl<S: PolicyScene> Leaf<S> for Policy<S>
where
    S::Feature: Send,
{
    fn on_running(&mut self, cx: &mut LeafContext<'_, S>) -> Status {
        if let Err(e) = observe_all(cx.ctx, &self.features, &mut self.obs) {
            tracing::warn!(leaf = %self.path, "policy: {e}");
            return Status::Failure;
        }
        if let Some(o) = &self.align {
            cx.ctx.hold_orientation(o);
        }
        let a = match self.session.run(&self.obs) {
            Ok(a) => a,
            Err(e) => {
                tracing::warn!(leaf = %self.path, "policy: {e}");
                return Status::Failure;
            }
        };
        command(cx.ctx, a, &self.path, "policy")
    }
}

/// A learned action through the guard: commanded (Running), or refused and counted (Failure).
/// Every learned leaf (`policy`, `agent`) acts through this.
pub(super) fn command<S: PolicyScene>(scene: &mut S, a: &[f32], leaf: &str, kind: &str) -> Status {
    if let Err(trip) = guard(a, S::action_bounds()) {
        tracing::debug!(leaf, ?trip, "{kind}: action refused");
        scene.refuse_action();
        return Status::Failure;
    }
    scene.act(a);
    Status::Running
}

/// Resolves a model path against the folder of the tree file that names it.
pub(super) fn resolve(file: &Path, model: &str) -> PathBuf {
    let m = Path::new(model);
    if m.is_absolute() {
        m.to_owned()
    } else {
        file.parent().unwrap_or(Path::new("")).join(m)
    }
}

fn build<S: PolicyScene>(
    a: &LeafArgs<'_>,
    cache: &Cache,
    with_align: bool,
    layout: &S::Layout,
) -> Result<Box<dyn Leaf<S>>, LeafError>
where
    S::Feature: Send,
{
    let model = a.literal_str("model")?.unwrap_or_default();
    let observation = a.literal_str("observation")?.unwrap_or_default();
    let (features, names) =
        parse_features::<S>(&observation, layout).map_err(|e| LeafError::Port {
            port: "observation".into(),
            source: Box::new(e),
        })?;
    let listed: Vec<&str> = list_items(&observation).collect();
    let declared = format!("observation [{}]", listed.join(", "));
    let width = declared_action::<S>(a)?;
    let align = if with_align {
        a.literal_str("align")?.filter(|s| !s.is_empty())
    } else {
        None
    };
    if let Some(o) = align.as_ref().filter(|_| width > S::default_action_width()) {
        return Err(LeafError::Conflict(format!(
            "`align: {o}` and the action's [{}] both turn the wrist: give one",
            S::action_names()[S::default_action_width()..width].join(", ")
        )));
    }
    let path = resolve(a.file(), &model);
    let actions = &S::action_names()[..width];
    let policy = load_cached(
        cache,
        &path,
        (names.len(), &declared),
        (width, &format!("action [{}]", actions.join(", "))),
    )?;
    Ok(Box::new(Policy::<S> {
        features: Arc::new(features),
        session: policy
            .session()
            .map_err(|e| LeafError::Model(Box::new(e)))?,
        obs: Vec::with_capacity(names.len()),
        align,
        path: a.path().to_owned(),
    }))
}

/// The model at `path` taking `inputs` (its width and what they are, for messages) and giving
/// `outputs`, loaded once per cache.
pub(super) fn load_cached(
    cache: &Cache,
    path: &Path,
    inputs: (usize, &str),
    outputs: (usize, &str),
) -> Result<Arc<OnnxPolicy>, LeafError> {
    let key = (path.to_owned(), inputs.0, outputs.0);
    // A thread that panicked while loading left nothing half-inserted: the map is whole.
    let mut c = cache
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    if let Some(p) = c.get(&key) {
        return Ok(p.clone());
    }
    let p = Arc::new(
        OnnxPolicy::load(path, inputs.0, inputs.1, outputs.0, outputs.1)
            .map_err(|e| LeafError::Model(Box::new(e)))?,
    );
    tracing::info!(model = %path.display(), load_s = p.load_s, "policy loaded");
    c.insert(key, p.clone());
    Ok(p)
}

/// The action width a learned leaf's `action` port declares (absent: the scene's default).
pub(super) fn declared_action<S: PolicyScene>(a: &LeafArgs<'_>) -> Result<usize, LeafError> {
    let list = a.literal_str("action")?.unwrap_or_default();
    parse_action::<S>(&list).map_err(|e| LeafError::Invalid(Box::new(e)))
}

/// The `action` port of the learned leaves.
pub(super) fn action_port<S: PolicyScene>(spec: KindSpec) -> KindSpec {
    let names = S::action_names();
    let default = S::default_action_width();
    let doc = if default == names.len() {
        format!("the action's components, [{}]", names.join(", "))
    } else {
        format!(
            "the action's components, [{}] by default; [{}] also commands {}",
            names[..default].join(", "),
            names.join(", "),
            names[default..].join(", ")
        )
    };
    spec.input_or::<String>("action", String::new(), &doc)
}

/// A `policy` leaf's constructor for worlds of `layout`, with its own cache of loaded models
/// (the `agent` leaf runs its model through one).
pub(super) fn builder<S: PolicyScene>(
    with_align: bool,
    layout: S::Layout,
) -> impl Fn(&LeafArgs<'_>) -> Result<Box<dyn Leaf<S>>, LeafError> + Send + Sync + 'static
where
    S::Feature: Send,
{
    let cache: Cache = Arc::default();
    move |a| build::<S>(a, &cache, with_align, &layout)
}

/// Registers `policy` for scene `S` in worlds of `layout`; `align` adds the arm's port that
/// keeps the fingers square to an object while the policy moves the grip point.
pub(crate) fn register<S: PolicyScene>(
    r: &mut Registry<S>,
    with_align: bool,
    layout: &S::Layout,
) -> Result<(), RegistryError>
where
    S::Feature: Send,
{
    let mut spec = KindSpec::action(
        "policy",
        "a learned ONNX policy: observation features in, the scene's action out, guarded",
    )
    .learned(crate::bt::Learned::Model)
    .input::<String>(
        "model",
        "ONNX file, relative to this tree file; stats in <model>.norm.json beside it, if any",
    )
    .input::<String>(
        "observation",
        "feature names, comma-separated, in the order the model takes them",
    );
    spec = action_port::<S>(spec);
    if with_align {
        spec = spec
            .input_or::<String>(
                "align",
                String::new(),
                "keep the fingers square to this object's faces (empty: hold the current yaw)",
            )
            .naming(crate::bt::Names::Object);
    }
    r.register(spec, Arc::new(builder::<S>(with_align, layout.clone())))
}
