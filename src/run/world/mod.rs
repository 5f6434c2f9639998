//! Reading a tree's world: its `world:` map, the scene file it names with `scene:` (which may
//! name a base scene of its own), and `--world KEY=VALUE` overrides, merged into one document
//! in which every field remembers where it was written. A field that does not parse or fails
//! its check is reported at that place: file, line and column, and the field's path.
//!
//! Where each error is reported, and how it is written, is `locate.rs`.
//!
//! Merging: maps merge key by key, the later writer winning; anything else (numbers, lists) is
//! replaced whole, and `key: ~` removes the key. Order: base scene, scene, the tree's `world:`, then the overrides. Relative
//! paths in a field (a robot's URDF) are taken relative to the file that wrote the field.

mod locate;

use std::collections::HashMap;
use std::io::Read as _;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use serde_yaml::{Mapping, Value};

use crate::bt::{LoadError, LoadErrors, Location, Plan};

/// Largest scene file accepted, bytes.
const MAX_SCENE_BYTES: usize = 1 << 20;
/// Deepest chain of scenes naming base scenes.
const MAX_SCENE_DEPTH: usize = 8;

/// Where a field was written.
#[derive(Clone, Debug, PartialEq)]
enum Origin {
    /// In a file, at a line and column.
    File(Arc<PathBuf>, usize, usize),
    /// By `--world` on the command line.
    Flag,
}

/// A tree's world, merged, with each field's origin.
#[derive(Clone, Debug)]
pub struct WorldDoc {
    /// The merged document.
    pub value: Value,
    origins: HashMap<String, Origin>,
    /// The tree file, where errors without a place of their own are reported.
    tree: Arc<PathBuf>,
    /// The scene kind the tree runs; a scene file that says another `kind:` is refused.
    kind: Option<&'static str>,
    /// The files in the order they were merged (a base scene first, the tree last), so that of
    /// two keys the earlier writer is known.
    layers: Vec<Arc<PathBuf>>,
}

fn slash_path(dotted: &str) -> String {
    dotted
        .replace('[', ".")
        .replace(']', "")
        .split('.')
        .filter(|s| !s.is_empty() && *s != "?")
        .collect::<Vec<_>>()
        .join("/")
}

/// The slash path of the first key under `v` written with a dot (`placement.range_m: 0.1`).
/// A key is one name: a dotted one would be read as an unknown field of its map and reported
/// where that map was first written, perhaps in another file.
fn dotted_key(v: &Value, path: &str) -> Option<String> {
    let join = |seg: &str| crate::bt::yaml::spans::join(path, seg);
    match v {
        Value::Mapping(m) => m.iter().find_map(|(k, child)| {
            let Value::String(s) = k else { return None };
            if s.contains('.') {
                Some(join(s))
            } else {
                dotted_key(child, &join(s))
            }
        }),
        Value::Sequence(items) => items
            .iter()
            .enumerate()
            .find_map(|(i, child)| dotted_key(child, &join(&i.to_string()))),
        _ => None,
    }
}

/// The error for a dotted key at `slash` (its file position `at`), `field` naming it as the
/// user reads it: how to write it nested instead.
fn dotted_key_error(
    file: &Arc<PathBuf>,
    at: (usize, usize),
    field: &str,
    slash: &str,
) -> LoadErrors {
    let key = slash.rsplit('/').next().unwrap_or(slash);
    let flag = slash.replace('/', ".");
    // `a.b.c` nested: `a: { b: { c: … } }`.
    let (first, rest) = key.split_once('.').unwrap_or((key, ""));
    let inner = rest
        .rsplit('.')
        .fold("…".to_owned(), |inner, p| format!("{{ {p}: {inner} }}"));
    let nested = format!("{first}: {inner}");
    LoadErrors(vec![LoadError {
        location: Location {
            file: file.clone(),
            line: at.0,
            col: at.1,
        },
        node_path: None,
        message: format!(
            "`{field}`: a key is one name, without a dot; write it nested, `{nested}` \
             (dotted keys are for `--world {flag}=…`)"
        ),
    }])
}

/// Merges `over` into `base`; `origins` of replaced subtrees are forgotten.
fn merge(base: &mut Value, over: Value, path: &str, origins: &mut HashMap<String, Origin>) {
    match (base, over) {
        (Value::Mapping(b), Value::Mapping(o)) => {
            for (k, v) in o {
                let seg = match &k {
                    Value::String(s) => s.clone(),
                    other => serde_yaml::to_string(other)
                        .unwrap_or_default()
                        .trim()
                        .to_owned(),
                };
                let p = if path.is_empty() {
                    seg
                } else {
                    format!("{path}/{seg}")
                };
                match b.get_mut(&k) {
                    Some(slot) if slot.is_mapping() && v.is_mapping() => {
                        merge(slot, v, &p, origins)
                    }
                    // `key: ~` removes what a base scene gave (an object, a fixture).
                    Some(_) if v.is_null() => {
                        let under = format!("{p}/");
                        origins.retain(|q, _| *q != p && !q.starts_with(&under));
                        b.remove(&k);
                    }
                    _ => {
                        let under = format!("{p}/");
                        origins.retain(|q, _| !q.starts_with(&under));
                        b.insert(k, v);
                    }
                }
            }
        }
        (b, o) => *b = o,
    }
}

impl WorldDoc {
    /// The tree's world: `scene:` (relative to the tree file) or, with none, `default_scene`,
    /// merged under the tree's `world:` and the `--world` overrides.
    pub fn read(
        plan: &Plan,
        default_scene: Option<&Path>,
        overrides: &[String],
    ) -> Result<WorldDoc, LoadErrors> {
        Self::read_kind(plan, None, default_scene, overrides)
    }

    /// [`WorldDoc::read`] for a tree of scene kind `kind`: each scene file's `kind:` (which it
    /// may give) must be that one.
    pub fn read_kind(
        plan: &Plan,
        kind: Option<&'static str>,
        default_scene: Option<&Path>,
        overrides: &[String],
    ) -> Result<WorldDoc, LoadErrors> {
        let tree = plan.file.clone();
        let tree_dir = tree.parent().map(Path::to_path_buf).unwrap_or_default();
        let mut doc = WorldDoc {
            value: Value::Mapping(Mapping::new()),
            origins: HashMap::new(),
            tree: tree.clone(),
            kind,
            layers: Vec::new(),
        };
        let mut world = plan
            .world
            .clone()
            .unwrap_or_else(|| Value::Mapping(Mapping::new()));
        let scene = match world.as_mapping_mut().and_then(|m| m.remove("scene")) {
            Some(Value::String(s)) => Some(tree_dir.join(s)),
            Some(other) => {
                let (line, col) = plan.world_location("scene").unwrap_or((0, 0));
                return Err(LoadErrors(vec![LoadError {
                    location: Location {
                        file: tree.clone(),
                        line,
                        col,
                    },
                    node_path: None,
                    message: format!(
                        "`world.scene` expects the path of a scene file; found {}",
                        crate::bt::yaml::describe_value(&other)
                    ),
                }]));
            }
            None => default_scene.map(Path::to_path_buf),
        };
        if let Some(s) = scene {
            doc.load_scene(&s, 0, (&tree, plan.world_location("scene")))?;
        }
        let at = &plan
            .docs
            .first()
            .map(|d| d.world_at.clone())
            .unwrap_or_default();
        if let Some(k) = dotted_key(&world, "") {
            let field = format!("world.{}", k.replace('/', "."));
            let pos = at.get(&k).copied().unwrap_or((0, 0));
            return Err(dotted_key_error(&tree, pos, &field, &k));
        }
        merge(&mut doc.value, world, "", &mut doc.origins);
        doc.layers.push(tree.clone());
        for (k, (line, col)) in at {
            if k != "scene" && !k.starts_with("scene/") {
                doc.origins
                    .insert(k.clone(), Origin::File(tree.clone(), *line, *col));
            }
        }
        doc.apply_overrides(overrides)?;
        Ok(doc)
    }

    /// Reads a scene file (and its base scenes) into the document.
    fn load_scene(
        &mut self,
        path: &Path,
        depth: usize,
        named_at: (&Arc<PathBuf>, Option<(usize, usize)>),
    ) -> Result<(), LoadErrors> {
        let file = Arc::new(path.to_path_buf());
        let named = |message: String| {
            let (line, col) = named_at.1.unwrap_or((0, 0));
            LoadErrors(vec![LoadError {
                location: Location {
                    file: named_at.0.clone(),
                    line,
                    col,
                },
                node_path: None,
                message,
            }])
        };
        if depth >= MAX_SCENE_DEPTH {
            return Err(named(format!(
                "scene {} names base scenes more than {MAX_SCENE_DEPTH} deep (a cycle?)",
                path.display()
            )));
        }
        let src = read_scene(path, &named)?;
        let at = |line: usize, col: usize, message: String| {
            LoadErrors(vec![LoadError {
                location: Location {
                    file: file.clone(),
                    line,
                    col,
                },
                node_path: None,
                message,
            }])
        };
        let positions = crate::bt::yaml::positions(&src, &crate::bt::Limits::default())
            .map_err(|(l, c, m)| at(l, c, m))?;
        let mut value: Value = serde_yaml::from_str(&src).map_err(|e| {
            let (l, c) = e.location().map_or((1, 1), |l| (l.line(), l.column()));
            at(l, c, format!("YAML error: {e}"))
        })?;
        let Some(map) = value.as_mapping_mut() else {
            return Err(at(
                1,
                1,
                "a scene file is a map of the scene's parameters".into(),
            ));
        };
        if let Some(k) = map.remove("kind") {
            let (l, c) = positions.get("kind").copied().unwrap_or((1, 1));
            self.check_kind(&k).map_err(|e| at(l, c, e.to_string()))?;
        }
        if let Some(base) = map.remove("scene") {
            let Value::String(b) = base else {
                let (l, c) = positions.get("scene").copied().unwrap_or((1, 1));
                return Err(at(
                    l,
                    c,
                    "`scene` expects the path of a base scene file".into(),
                ));
            };
            let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
            self.load_scene(
                &dir.join(b),
                depth + 1,
                (&file, positions.get("scene").copied()),
            )?;
        }
        if let Some(k) = dotted_key(&value, "") {
            let pos = positions.get(&k).copied().unwrap_or((1, 1));
            return Err(dotted_key_error(&file, pos, &k.replace('/', "."), &k));
        }
        merge(&mut self.value, value, "", &mut self.origins);
        self.layers.push(file.clone());
        for (k, (l, c)) in positions {
            if k != "scene" && k != "kind" {
                self.origins.insert(k, Origin::File(file.clone(), l, c));
            }
        }
        Ok(())
    }

    /// A scene file's `kind:` is a kind's name, and the tree's where the tree names one.
    fn check_kind(&self, k: &Value) -> Result<(), KindError> {
        match (k.as_str(), self.kind) {
            (Some(k), Some(want)) if k != want => Err(KindError::Other {
                found: k.to_owned(),
                want,
            }),
            (Some(_), _) => Ok(()),
            (None, _) => Err(KindError::NotAName),
        }
    }

    /// Applies `--world KEY=VALUE` overrides (dotted keys reach into nested maps).
    fn apply_overrides(&mut self, sets: &[String]) -> Result<(), LoadErrors> {
        let flag = |message: String| {
            LoadErrors(vec![LoadError {
                location: Location::file(self.tree.clone()),
                node_path: None,
                message,
            }])
        };
        for set in sets {
            let Some((key, value)) = set.split_once('=') else {
                return Err(flag(format!("--world {set}: expected KEY=VALUE")));
            };
            let value: Value = serde_yaml::from_str(value)
                .map_err(|e| flag(format!("--world {set}: the value is not YAML: {e}")))?;
            let parts: Vec<&str> = key.split('.').collect();
            if parts.iter().any(|p| p.is_empty()) {
                return Err(flag(format!("--world {set}: `{key}` is not a dotted key")));
            }
            let mut over = value;
            for p in parts.iter().rev() {
                let mut m = Mapping::new();
                m.insert(Value::String((*p).to_owned()), over);
                over = Value::Mapping(m);
            }
            if let Some(at) = first_non_map(&self.value, &parts) {
                return Err(flag(format!("--world {set}: `{at}` is not a map")));
            }
            // Maps merge, so what the flag leaves of a base's map keeps its origin; every key
            // the flag writes is its.
            let mut written = Vec::new();
            key_paths(&over, "", &mut written);
            merge(&mut self.value, over, "", &mut self.origins);
            for k in written {
                self.origins.insert(k, Origin::Flag);
            }
        }
        Ok(())
    }

    /// Rewrites the relative path at `field` (slash path) to be relative to the file that wrote
    /// it; a path given by `--world` stays relative to the working directory.
    pub fn resolve_path(&mut self, field: &str) {
        let dir = match self.origin(field) {
            Some(Origin::File(f, ..)) => f.parent().map(Path::to_path_buf).unwrap_or_default(),
            _ => PathBuf::new(),
        };
        let mut node = &mut self.value;
        for seg in field.split('/') {
            match node.get_mut(seg) {
                Some(n) => node = n,
                None => return,
            }
        }
        if let Value::String(s) = node
            && Path::new(s.as_str()).is_relative()
        {
            *s = dir.join(&*s).display().to_string();
        }
    }
}

/// The slash path of every key in `v`, nested maps' keys included.
fn key_paths(v: &Value, path: &str, out: &mut Vec<String>) {
    if let Value::Mapping(m) = v {
        for (k, child) in m {
            let Value::String(s) = k else { continue };
            let p = crate::bt::yaml::spans::join(path, s);
            key_paths(child, &p, out);
            out.push(p);
        }
    }
}

/// The dotted path of the first value along `parts` that is not a map, if one is.
fn first_non_map(v: &Value, parts: &[&str]) -> Option<String> {
    let mut node = v;
    for (i, p) in parts.iter().enumerate().take(parts.len().saturating_sub(1)) {
        match node.get(*p) {
            Some(n) if n.is_mapping() => node = n,
            Some(_) => return Some(parts[..=i].join(".")),
            None => return None,
        }
    }
    None
}

/// A scene file's `kind:` that cannot be.
#[derive(Debug, thiserror::Error)]
enum KindError {
    /// Another kind than the tree's.
    #[error("this scene is of kind `{found}`, and the tree's `task:` runs a `{want}` scene")]
    Other { found: String, want: &'static str },
    /// Not a name.
    #[error(
        "`kind` expects the scene's kind by name ({})",
        crate::run::kind_names()
    )]
    NotAName,
}

/// A scene file's text: no more than the limit and one byte is read (a device, `/dev/zero`,
/// never ends), and a longer file is refused.
fn read_scene(path: &Path, named: &dyn Fn(String) -> LoadErrors) -> Result<String, LoadErrors> {
    let mut src = String::new();
    std::fs::File::open(path)
        .and_then(|f| f.take(MAX_SCENE_BYTES as u64 + 1).read_to_string(&mut src))
        .map_err(|e| {
            named(format!(
                "cannot read the scene file {}: {e}",
                path.display()
            ))
        })?;
    if src.len() > MAX_SCENE_BYTES {
        let file = Arc::new(path.to_path_buf());
        return Err(LoadErrors(vec![LoadError {
            location: Location {
                file,
                line: 0,
                col: 0,
            },
            node_path: None,
            message: format!(
                "scene file has more than {MAX_SCENE_BYTES} bytes, the limit for scene files"
            ),
        }]));
    }
    Ok(src)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn maps_merge_and_the_rest_is_replaced() {
        let mut a: Value = serde_yaml::from_str("{a: {b: 1, c: [1, 2]}, d: 3}").unwrap();
        let b: Value = serde_yaml::from_str("{a: {c: [9]}, d: ~, e: 4}").unwrap();
        let mut o = HashMap::new();
        merge(&mut a, b, "", &mut o);
        let want: Value = serde_yaml::from_str("{a: {b: 1, c: [9]}, e: 4}").unwrap();
        assert_eq!(a, want);
    }
}
