//! serde_yaml's value of a tree file → [`TreeDoc`]: the header, blackboard, includes, subtrees
//! and the node tree, each node's shape read in `node.rs` and its ports checked in `check.rs`. Errors
//! are collected, not returned at the first, and each is located through the span map.

use std::path::PathBuf;
use std::sync::Arc;

use serde_yaml::Value as Y;

use super::literal::{describe, infer};
use super::spans::{SpanMap, join};
use crate::bt::doc::{BlackboardEntry, SubtreeDoc, TreeDoc};
use crate::bt::error::{LoadError, Location};
use crate::bt::registry::{KindSpec, suggest};

/// The format version this build reads.
pub const FORMAT_VERSION: i64 = 1;

const HEADER_KEYS: [&str; 8] = [
    "version",
    "task",
    "rate_hz",
    "world",
    "blackboard",
    "include",
    "tree",
    "subtrees",
];

/// What the parser needs from a registry: kind declarations by name.
pub(crate) trait Kinds {
    fn kind(&self, name: &str) -> Option<&KindSpec>;
    fn suggest(&self, name: &str) -> Option<&str>;
}

impl<C> Kinds for crate::bt::Registry<C> {
    fn kind(&self, name: &str) -> Option<&KindSpec> {
        crate::bt::Registry::kind(self, name)
    }
    fn suggest(&self, name: &str) -> Option<&str> {
        crate::bt::Registry::suggest(self, name)
    }
}

pub(crate) struct Parser<'a> {
    pub(super) file: Arc<PathBuf>,
    pub(super) spans: &'a SpanMap,
    pub(super) kinds: &'a dyn Kinds,
    pub(crate) errors: Vec<LoadError>,
}

/// `{key}` → `Some(Ok(key))`; a braced string that is not a key → `Some(Err(..))`.
pub(crate) fn reference(s: &str) -> Option<Result<&str, BadKey>> {
    let inner = s.strip_prefix('{')?.strip_suffix('}')?;
    let ok = inner.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_')
        && inner.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
    Some(if ok {
        Ok(inner)
    } else {
        Err(BadKey(s.to_owned()))
    })
}

/// A braced string that is not a blackboard key (`{a-b}`).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("`{0}` is not a blackboard reference: a key is letters, digits and `_`")]
pub(crate) struct BadKey(pub(crate) String);

/// A flow map `{key: null}` is what an unquoted `{key}` becomes in YAML.
pub(super) fn unquoted_ref(v: &Y) -> Option<String> {
    let m = v.as_mapping()?;
    if m.len() != 1 {
        return None;
    }
    let (k, val) = m.iter().next()?;
    (val.is_null()).then(|| k.as_str().map(|k| format!("\"{{{k}}}\"")))?
}

impl<'a> Parser<'a> {
    pub(crate) fn new(file: Arc<PathBuf>, spans: &'a SpanMap, kinds: &'a dyn Kinds) -> Self {
        Parser {
            file,
            spans,
            kinds,
            errors: Vec::new(),
        }
    }

    pub(super) fn loc_value(&self, ypath: &str) -> Location {
        let p = self.spans.value(ypath);
        Location {
            file: self.file.clone(),
            line: p.line,
            col: p.col,
        }
    }

    pub(super) fn loc_key(&self, ypath: &str) -> Location {
        let p = self.spans.key(ypath);
        Location {
            file: self.file.clone(),
            line: p.line,
            col: p.col,
        }
    }

    pub(super) fn err(&mut self, location: Location, node_path: Option<&str>, message: String) {
        self.errors.push(LoadError {
            location,
            node_path: node_path.map(str::to_owned),
            message,
        });
    }

    pub(super) fn keys_of<'v>(
        &mut self,
        m: &'v serde_yaml::Mapping,
        ypath: &str,
        node: Option<&str>,
    ) -> Vec<(&'v str, &'v Y)> {
        let mut out = Vec::with_capacity(m.len());
        for (k, v) in m {
            match k.as_str() {
                Some(s) => out.push((s, v)),
                None => {
                    let l = self.loc_value(ypath);
                    self.err(
                        l,
                        node,
                        format!("keys must be strings; found {}", describe(k)),
                    );
                }
            }
        }
        out
    }

    /// Parses a whole file's value.
    pub(crate) fn file(&mut self, top: &Y, base: &std::path::Path) -> Option<TreeDoc> {
        let Some(m) = top.as_mapping() else {
            let l = self.loc_value("");
            self.err(
                l,
                None,
                format!(
                    "a tree file is a map with `version`, `tree`, ...; found {}",
                    describe(top)
                ),
            );
            return None;
        };
        let mut doc = TreeDoc {
            file: self.file.clone(),
            task: None,
            rate_hz: 20.0,
            rate_at: None,
            world: None,
            world_at: Default::default(),
            blackboard: Vec::new(),
            includes: Vec::new(),
            root: None,
            subtrees: Vec::new(),
        };
        let mut version_seen = false;
        for (k, v) in self.keys_of(m, "", None) {
            let yp = k.to_owned();
            match k {
                "version" => {
                    version_seen = true;
                    self.version(v, &yp);
                }
                "task" | "rate_hz" | "world" => self.header_value(k, v, &yp, &mut doc),
                "blackboard" => self.blackboard(v, &mut doc),
                "include" => self.includes(v, base, &mut doc),
                "tree" => doc.root = self.node(v, &yp, "tree"),
                "subtrees" => self.subtrees(v, &mut doc),
                other => {
                    let l = self.loc_key(&yp);
                    let hint = suggest(other, HEADER_KEYS)
                        .map(|s| format!("; did you mean `{s}`?"))
                        .unwrap_or_default();
                    self.err(
                        l,
                        None,
                        format!(
                            "unknown top-level key `{other}`{hint} (expected one of: {})",
                            HEADER_KEYS.join(", ")
                        ),
                    );
                }
            }
        }
        if !version_seen {
            let l = self.loc_value("");
            self.err(
                l,
                None,
                format!("missing `version: {FORMAT_VERSION}` at the top of the file"),
            );
        }
        Some(doc)
    }

    /// The format version, which must be this arbor's.
    fn version(&mut self, v: &Y, yp: &str) {
        match v.as_i64() {
            Some(FORMAT_VERSION) => {}
            Some(n) => {
                let l = self.loc_value(yp);
                self.err(
                    l,
                    None,
                    format!(
                        "unsupported format version {n}; this arbor reads version {FORMAT_VERSION}"
                    ),
                );
            }
            None => {
                let l = self.loc_value(yp);
                self.err(
                    l,
                    None,
                    format!(
                        "`version` expects an integer ({FORMAT_VERSION}); found {}",
                        describe(v)
                    ),
                );
            }
        }
    }

    /// `task`, `rate_hz` or `world`.
    fn header_value(&mut self, k: &str, v: &Y, yp: &str, doc: &mut TreeDoc) {
        match k {
            "task" => match v.as_str() {
                Some(s) => doc.task = Some(s.to_owned()),
                None => {
                    let l = self.loc_value(yp);
                    self.err(
                        l,
                        None,
                        format!(
                            "`task` expects a string naming the world; found {}",
                            describe(v)
                        ),
                    );
                }
            },
            "rate_hz" => match v.as_f64() {
                Some(r) if r.is_finite() && r > 0.0 => {
                    doc.rate_hz = r;
                    doc.rate_at = Some(self.loc_value(yp));
                }
                _ => {
                    let l = self.loc_value(yp);
                    self.err(
                        l,
                        None,
                        format!(
                            "`rate_hz` expects a positive number of ticks per second; found {}",
                            describe(v)
                        ),
                    );
                }
            },
            "world" => match v {
                Y::Mapping(_) => doc.world = Some(v.clone()),
                _ => {
                    let l = self.loc_value(yp);
                    self.err(
                        l,
                        None,
                        format!(
                            "`world` expects a map of the world's parameters; found {}",
                            describe(v)
                        ),
                    );
                }
            },
            _ => {}
        }
    }

    fn blackboard(&mut self, v: &Y, doc: &mut TreeDoc) {
        let Some(m) = v.as_mapping() else {
            if !v.is_null() {
                let l = self.loc_value("blackboard");
                self.err(
                    l,
                    None,
                    format!(
                        "`blackboard` expects a map of key: value; found {}",
                        describe(v)
                    ),
                );
            }
            return;
        };
        for (k, val) in self.keys_of(m, "blackboard", None) {
            let yp = join("blackboard", k);
            if !matches!(reference(&format!("{{{k}}}")), Some(Ok(_))) {
                let l = self.loc_key(&yp);
                self.err(
                    l,
                    None,
                    format!("blackboard key `{k}` is not a valid key: letters, digits and `_`"),
                );
                continue;
            }
            match infer(val) {
                Some(value) => {
                    let location = self.loc_value(&yp);
                    doc.blackboard.push(BlackboardEntry {
                        key: k.to_owned(),
                        value,
                        location,
                    });
                }
                None => {
                    let l = self.loc_value(&yp);
                    self.err(l, None, format!("blackboard key `{k}` expects a bool, number, string or list of numbers; found {}", describe(val)));
                }
            }
        }
    }

    /// A subtree's `ports:`: each port's default, a literal as `blackboard:` takes it.
    fn ports(&mut self, v: &Y, yp: &str, subtree: &str) -> Vec<BlackboardEntry> {
        let Some(m) = v.as_mapping() else {
            let l = self.loc_value(yp);
            let m = format!(
                "`ports` of subtree `{subtree}` expects a map of port: default; found {}",
                describe(v)
            );
            self.err(l, None, m);
            return Vec::new();
        };
        let mut out = Vec::new();
        for (k, val) in self.keys_of(m, yp, None) {
            let kp = join(yp, k);
            let location = self.loc_value(&kp);
            if !matches!(reference(&format!("{{{k}}}")), Some(Ok(_))) {
                let l = self.loc_key(&kp);
                let m = format!(
                    "port `{k}` of subtree `{subtree}` is not a valid key: letters, digits and `_`"
                );
                self.err(l, None, m);
                continue;
            }
            match infer(val) {
                Some(value) => out.push(BlackboardEntry {
                    key: k.to_owned(),
                    value,
                    location,
                }),
                None => {
                    let m = format!(
                        "port `{k}` of subtree `{subtree}` expects a default bool, number, string or list of numbers; found {}",
                        describe(val)
                    );
                    self.err(location, None, m);
                }
            }
        }
        out
    }

    fn includes(&mut self, v: &Y, base: &std::path::Path, doc: &mut TreeDoc) {
        let items: Vec<(String, &Y)> = match v {
            Y::Sequence(s) => s
                .iter()
                .enumerate()
                .map(|(i, x)| (join("include", &i.to_string()), x))
                .collect(),
            Y::String(_) => vec![("include".to_owned(), v)],
            _ => {
                let l = self.loc_value("include");
                self.err(
                    l,
                    None,
                    format!(
                        "`include` expects a list of file paths; found {}",
                        describe(v)
                    ),
                );
                return;
            }
        };
        for (yp, x) in items {
            match x.as_str() {
                Some(p) => doc.includes.push((base.join(p), self.loc_value(&yp))),
                None => {
                    let l = self.loc_value(&yp);
                    self.err(
                        l,
                        None,
                        format!("`include` expects file paths; found {}", describe(x)),
                    );
                }
            }
        }
    }

    fn subtrees(&mut self, v: &Y, doc: &mut TreeDoc) {
        let Some(m) = v.as_mapping() else {
            let l = self.loc_value("subtrees");
            self.err(
                l,
                None,
                format!(
                    "`subtrees` expects a map of name: node; found {}",
                    describe(v)
                ),
            );
            return;
        };
        for (name, body) in self.keys_of(m, "subtrees", None) {
            let yp = join("subtrees", name);
            let location = self.loc_key(&yp);
            if self.kinds.kind(name).is_some() || name == "subtree" {
                self.err(
                    location.clone(),
                    None,
                    format!("subtree name `{name}` is taken by a node kind; choose another"),
                );
                continue;
            }
            let path = format!("subtrees/{name}");
            // The long form, `{ ports: {...}, tree: node }`, gives its ports' defaults.
            let long = body.as_mapping().filter(|m| {
                m.contains_key("tree")
                    && m.keys()
                        .all(|k| matches!(k.as_str(), Some("tree" | "ports")))
            });
            if long.is_none() && body.as_mapping().is_some_and(|m| m.contains_key("ports")) {
                let l = self.loc_key(&join(&yp, "ports"));
                let m = format!(
                    "subtree `{name}` gives `ports:`; its node then goes under `tree:` (`{name}: {{ ports: {{...}}, tree: <node> }}`)"
                );
                self.err(l, None, m);
                continue;
            }
            let (body, yp_root, defaults) = match long {
                Some(m) => {
                    let ports = m
                        .get("ports")
                        .map(|p| self.ports(p, &join(&yp, "ports"), name));
                    (&m["tree"], join(&yp, "tree"), ports.unwrap_or_default())
                }
                None => (body, yp.clone(), Vec::new()),
            };
            if let Some(root) = self.node(body, &yp_root, &path) {
                doc.subtrees.push(SubtreeDoc {
                    name: name.to_owned(),
                    location,
                    root,
                    defaults,
                });
            }
        }
    }
}
