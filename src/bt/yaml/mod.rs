//! The YAML tree format: reading a tree file and the files it includes into a checked
//! [`Plan`]. serde_yaml (pinned; archived upstream) deserialises; a span-aware saphyr pass runs
//! first to guard the limits and to give every value a line and column.

mod check;
mod literal;
mod node;
pub(crate) mod parse;
pub(crate) mod spans;

pub use parse::FORMAT_VERSION;
pub use spans::Limits;

/// `a`/`an` and a short description of a YAML value, for "found …" in messages.
pub fn describe_value(v: &serde_yaml::Value) -> String {
    literal::describe(v)
}

/// Where each key of a YAML document starts (line, column), by its slash path.
pub type Positions = std::collections::HashMap<String, (usize, usize)>;

/// Where each entry of a YAML document starts (line, column, from 1), by its path of keys and
/// indices joined with `/` (`robot/osc/kp`, `robot/q0/3`), checked against `limits` (depth,
/// aliases, duplicate keys). For other YAML files than trees (scene files) that want located
/// errors; an error gives its line, column and message.
pub fn positions(src: &str, limits: &Limits) -> Result<Positions, (usize, usize, String)> {
    let spans = spans::scan(src, limits).map_err(|f| (f.pos.line, f.pos.col, f.message))?;
    Ok(spans
        .all()
        .into_iter()
        .map(|(k, p)| (k, (p.line, p.col)))
        .collect())
}

use std::collections::HashSet;
use std::io::Read as _;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::Context;
use super::doc::TreeDoc;
use super::error::{LoadError, LoadErrors, Location};
use super::expand::Expander;
use super::plan::Plan;
use super::registry::Registry;
use super::tree::Tree;
use super::value::ValueType;

/// Loads tree files against a registry.
pub struct Loader<'r, C> {
    registry: &'r Registry<C>,
    limits: Limits,
    external: Vec<(String, ValueType)>,
}

fn file_error(file: &Arc<PathBuf>, at: Option<&Location>, message: String) -> LoadError {
    LoadError {
        location: at.cloned().unwrap_or_else(|| Location::file(file.clone())),
        node_path: None,
        message,
    }
}

impl<'r, C: Context + 'static> Loader<'r, C> {
    /// A loader with the default limits and no world-provided keys.
    pub fn new(registry: &'r Registry<C>) -> Self {
        Loader {
            registry,
            limits: Limits::default(),
            external: Vec::new(),
        }
    }

    /// Replaces the limits.
    #[must_use]
    pub fn limits(mut self, limits: Limits) -> Self {
        self.limits = limits;
        self
    }

    /// Declares a root blackboard key that the world writes, so trees may read it.
    #[must_use]
    pub fn external_key(mut self, name: &str, ty: ValueType) -> Self {
        self.external.push((name.to_owned(), ty));
        self
    }

    /// Reads, parses and checks a tree file and its includes.
    pub fn plan(&self, path: &Path) -> Result<Plan, LoadErrors> {
        let main = Arc::new(path.to_path_buf());
        let src = self.read(&main, None)?;
        self.plan_source(main, &src)
    }

    /// As [`Loader::plan`], for a tree held in memory; `name` stands for its file in messages
    /// and includes resolve against its folder.
    pub fn plan_str(&self, name: &str, src: &str) -> Result<Plan, LoadErrors> {
        self.plan_source(Arc::new(PathBuf::from(name)), src)
    }

    /// Plans and builds one tree.
    pub fn load(&self, path: &Path) -> Result<(Plan, Tree<C>), LoadErrors> {
        let plan = self.plan(path)?;
        let tree = plan.build(self.registry)?;
        Ok((plan, tree))
    }

    fn read(&self, file: &Arc<PathBuf>, at: Option<&Location>) -> Result<String, LoadError> {
        let what = if at.is_some() {
            format!("included file `{}`", file.display())
        } else {
            "tree file".to_owned()
        };
        let meta = std::fs::metadata(file.as_path())
            .map_err(|e| file_error(file, at, format!("cannot read {what}: {e}")))?;
        if meta.is_dir() {
            return Err(file_error(
                file,
                at,
                format!("cannot read {what}: it is a directory"),
            ));
        }
        if meta.len() > self.limits.max_bytes as u64 {
            return Err(file_error(
                file,
                at,
                format!(
                    "{what} is {} bytes; tree files are limited to {} bytes",
                    meta.len(),
                    self.limits.max_bytes
                ),
            ));
        }
        // A device or a pipe (`/dev/zero`) has no length to check first: the read is bounded.
        let mut bytes = Vec::new();
        std::fs::File::open(file.as_path())
            .and_then(|f| {
                f.take(self.limits.max_bytes as u64 + 1)
                    .read_to_end(&mut bytes)
            })
            .map_err(|e| file_error(file, at, format!("cannot read {what}: {e}")))?;
        if bytes.len() > self.limits.max_bytes {
            return Err(file_error(
                file,
                at,
                format!(
                    "{what} has more than {} bytes, the limit for tree files",
                    self.limits.max_bytes
                ),
            ));
        }
        String::from_utf8(bytes).map_err(|e| {
            file_error(
                file,
                at,
                format!(
                    "{what} is not UTF-8 text (invalid byte at offset {})",
                    e.utf8_error().valid_up_to()
                ),
            )
        })
    }

    fn parse(&self, file: Arc<PathBuf>, src: &str) -> Result<TreeDoc, LoadErrors> {
        let at = |line: usize, col: usize| Location {
            file: file.clone(),
            line,
            col,
        };
        if src.len() > self.limits.max_bytes {
            let m = format!(
                "tree file is {} bytes; tree files are limited to {} bytes",
                src.len(),
                self.limits.max_bytes
            );
            return Err(file_error(&file, None, m).into());
        }
        let spans = spans::scan(src, &self.limits).map_err(|f| LoadError {
            location: at(f.pos.line, f.pos.col),
            node_path: None,
            message: f.message,
        })?;
        let value: serde_yaml::Value = serde_yaml::from_str(src).map_err(|e| {
            let (line, col) = e.location().map_or((1, 1), |l| (l.line(), l.column()));
            LoadError {
                location: at(line, col),
                node_path: None,
                message: format!("YAML error: {e}"),
            }
        })?;
        let base = file.parent().map(Path::to_path_buf).unwrap_or_default();
        let mut p = parse::Parser::new(file.clone(), &spans, self.registry);
        let doc = p.file(&value, &base);
        match doc {
            Some(mut d) if p.errors.is_empty() => {
                d.world_at = spans
                    .under("world")
                    .into_iter()
                    .map(|(k, pos)| (k, (pos.line, pos.col)))
                    .collect();
                Ok(d)
            }
            _ => Err(LoadErrors(p.errors)),
        }
    }

    fn plan_source(&self, main: Arc<PathBuf>, src: &str) -> Result<Plan, LoadErrors> {
        let mut errors = Vec::new();
        let mut docs = Vec::new();
        match self.parse(main.clone(), src) {
            Ok(d) => docs.push(d),
            Err(e) => errors.extend(e.0),
        }
        if docs.is_empty() {
            return Err(LoadErrors(errors));
        }
        if docs[0].root.is_none() {
            errors.push(LoadError {
                location: Location {
                    file: main.clone(),
                    line: 1,
                    col: 1,
                },
                node_path: None,
                message: "missing `tree:` (the root node)".into(),
            });
        }
        self.includes(&mut docs, &mut errors);
        let (mut ex, dup) = Expander::new(self.registry, &docs, self.limits.max_tree_nodes);
        errors.extend(dup);
        let recursion = ex.check_recursion();
        if !recursion && errors.is_empty() {
            ex.expand_root(&docs[0], &self.external);
        }
        let (nodes, slots, expand_errors) = ex.finish();
        errors.extend(expand_errors);
        if !errors.is_empty() {
            return Err(LoadErrors(errors));
        }
        Ok(Plan {
            file: main,
            task: docs[0].task.clone(),
            rate_hz: docs[0].rate_hz,
            world: docs[0].world.clone(),
            nodes,
            slots,
            docs,
        })
    }

    /// Loads every included file once, depth first, reporting include cycles.
    fn includes(&self, docs: &mut Vec<TreeDoc>, errors: &mut Vec<LoadError>) {
        let key = |p: &Path| std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf());
        let mut seen: HashSet<PathBuf> = HashSet::from([key(&docs[0].file)]);
        // (doc index, next include index, chain of files)
        let mut stack: Vec<(usize, usize)> = vec![(0, 0)];
        while let Some((d, i)) = stack.last_mut() {
            let (d, i_now) = (*d, *i);
            if i_now >= docs[d].includes.len() {
                stack.pop();
                continue;
            }
            *i += 1;
            let (path, loc) = docs[d].includes[i_now].clone();
            let k = key(&path);
            let chain: Vec<PathBuf> = stack.iter().map(|(d, _)| key(&docs[*d].file)).collect();
            if chain.contains(&k) {
                let names: Vec<String> = stack
                    .iter()
                    .map(|(d, _)| docs[*d].file.display().to_string())
                    .chain([path.display().to_string()])
                    .collect();
                errors.push(LoadError {
                    location: loc,
                    node_path: None,
                    message: format!("include cycle: {}", names.join(" -> ")),
                });
                continue;
            }
            if !seen.insert(k) {
                continue;
            }
            let file = Arc::new(path);
            match self
                .read(&file, Some(&loc))
                .map_err(LoadErrors::from)
                .and_then(|src| self.parse(file.clone(), &src))
            {
                Ok(doc) => {
                    docs.push(doc);
                    stack.push((docs.len() - 1, 0));
                }
                Err(e) => errors.extend(e.0),
            }
        }
    }
}
