//! serde_yaml's value of a tree file → [`TreeDoc`]: the header, blackboard, includes, subtrees
//! and the node tree, each node's shape read here and its ports checked in `check.rs`. Errors
//! are collected, not returned at the first, and each is located through the span map.

use std::path::PathBuf;
use std::sync::Arc;

use serde_yaml::Value as Y;

use super::literal::{describe, infer};
use super::spans::{SpanMap, join};
use crate::bt::doc::{
    BlackboardEntry, CallDoc, NodeDoc, ParamDoc, ParamValue, SubtreeDoc, TreeDoc,
};
use crate::bt::error::{LoadError, Location};
use crate::bt::registry::{KindSpec, NodeClass, PortSpec, suggest};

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
                    match v.as_i64() {
                        Some(FORMAT_VERSION) => {}
                        Some(n) => {
                            let l = self.loc_value(&yp);
                            self.err(l, None, format!("unsupported format version {n}; this arbor reads version {FORMAT_VERSION}"));
                        }
                        None => {
                            let l = self.loc_value(&yp);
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
                "task" => match v.as_str() {
                    Some(s) => doc.task = Some(s.to_owned()),
                    None => {
                        let l = self.loc_value(&yp);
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
                "rate_hz" => {
                    match v.as_f64() {
                        Some(r) if r.is_finite() && r > 0.0 => doc.rate_hz = r,
                        _ => {
                            let l = self.loc_value(&yp);
                            self.err(l, None, format!("`rate_hz` expects a positive number of ticks per second; found {}", describe(v)));
                        }
                    }
                }
                "world" => match v {
                    Y::Mapping(_) => doc.world = Some(v.clone()),
                    _ => {
                        let l = self.loc_value(&yp);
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
            if let Some(root) = self.node(body, &yp, &path) {
                doc.subtrees.push(SubtreeDoc {
                    name: name.to_owned(),
                    location,
                    root,
                });
            }
        }
    }

    /// Parses a node at YAML path `yp`. `prefix` is the node path up to (not including) this
    /// node's label; `index` its place among its parent's children.
    pub(super) fn node(&mut self, v: &Y, yp: &str, prefix: &str) -> Option<NodeDoc> {
        let (kind, body, kind_yp) = match v {
            Y::Mapping(m) if m.contains_key("subtree") => return self.call(m, yp, prefix),
            _ => self.node_head(v, yp, prefix)?,
        };
        let path = format!("{prefix}/{kind}");
        let location = self.loc_key(&kind_yp);
        let Some(spec) = self.kinds.kind(kind).cloned() else {
            let hint = self
                .kinds
                .suggest(kind)
                .map(|s| format!("; did you mean `{s}`?"))
                .unwrap_or_default();
            self.err(
                location,
                Some(&path),
                format!("unknown node kind `{kind}`{hint}"),
            );
            return None;
        };
        let body = body.filter(|b| !b.is_null());
        let mut node = NodeDoc {
            kind: kind.to_owned(),
            location: location.clone(),
            path: path.clone(),
            params: Vec::new(),
            children: Vec::new(),
            call: None,
        };
        let at = At {
            spec: &spec,
            kind,
            body,
            kind_yp: &kind_yp,
            path: &path,
            location: &location,
        };
        match spec.class {
            NodeClass::Action | NodeClass::Condition | NodeClass::SubTree => {
                self.leaf_body(&at, &mut node)?
            }
            NodeClass::Control => self.control_body(&at, &mut node)?,
            NodeClass::Decorator => self.decorator_body(&at, &mut node),
        }
        Some(node)
    }

    /// A node's kind, its body and the YAML path of its kind: a bare name, or a map with one
    /// key.
    fn node_head<'v>(
        &mut self,
        v: &'v Y,
        yp: &str,
        prefix: &str,
    ) -> Option<(&'v str, Option<&'v Y>, String)> {
        Some(match v {
            Y::String(s) => (s.as_str(), None, yp.to_owned()),
            Y::Mapping(m) => {
                let keys = self.keys_of(m, yp, Some(prefix));
                match keys.as_slice() {
                    [(k, b)] => (*k, Some(*b), join(yp, k)),
                    [] => {
                        let l = self.loc_value(yp);
                        self.err(l, Some(prefix), "expected a node: a map with one key, its kind (e.g. `sequence: [...]`); found an empty map".into());
                        return None;
                    }
                    many => {
                        let l = self.loc_value(yp);
                        let names: Vec<String> =
                            many.iter().map(|(k, _)| format!("`{k}`")).collect();
                        self.err(
                            l,
                            Some(prefix),
                            format!(
                                "expected a node: a map with one key, its kind; found {} keys {}",
                                names.len(),
                                names.join(", ")
                            ),
                        );
                        return None;
                    }
                }
            }
            other => {
                let l = self.loc_value(yp);
                self.err(
                    l,
                    Some(prefix),
                    format!(
                        "expected a node (a kind name, or a map with one key, its kind); found {}",
                        describe(other)
                    ),
                );
                return None;
            }
        })
    }

    /// A leaf's parameters.
    fn leaf_body(&mut self, at: &At<'_>, node: &mut NodeDoc) -> Option<()> {
        let At {
            spec,
            kind,
            body,
            kind_yp,
            path,
            location,
        } = *at;
        let mut attempted = Vec::new();
        match body {
            None => {}
            Some(Y::Mapping(m)) => attempted = self.params(&spec, m, &kind_yp, &path, node, &[]),
            Some(other) => {
                let l = self.loc_value(&kind_yp);
                self.err(
                    l,
                    Some(&path),
                    format!(
                        "`{kind}` is a leaf and takes a map of parameters; found {}",
                        describe(other)
                    ),
                );
                return None;
            }
        }
        self.check_required(&spec, node, &location, &path, &attempted);
        Some(())
    }

    /// A control node's parameters and children.
    fn control_body(&mut self, at: &At<'_>, node: &mut NodeDoc) -> Option<()> {
        let At {
            spec,
            kind,
            body,
            kind_yp,
            path,
            location,
        } = *at;
        let mut attempted = Vec::new();
        let kids: Option<(&Y, String)> = match body {
            Some(s @ Y::Sequence(_)) => Some((s, kind_yp.to_owned())),
            Some(Y::Mapping(m)) => {
                attempted = self.params(&spec, m, &kind_yp, &path, node, &["children"]);
                match m.get("children") {
                    Some(c) => Some((c, join(&kind_yp, "children"))),
                    None => {
                        self.err(
                            location.clone(),
                            Some(&path),
                            format!(
                                "`{kind}` needs `children: [...]` ({})",
                                spec.arity.describe()
                            ),
                        );
                        None
                    }
                }
            }
            None => {
                self.err(
                    location.clone(),
                    Some(&path),
                    format!("`{kind}` needs {}; found none", spec.arity.describe()),
                );
                None
            }
            Some(other) => {
                let l = self.loc_value(&kind_yp);
                self.err(
                    l,
                    Some(&path),
                    format!(
                        "`{kind}` expects a list of children; found {}",
                        describe(other)
                    ),
                );
                None
            }
        };
        if let Some((list, list_yp)) = kids {
            let Some(items) = list.as_sequence() else {
                let l = self.loc_value(&list_yp);
                self.err(
                    l,
                    Some(&path),
                    format!(
                        "`children` expects a list of nodes; found {}",
                        describe(list)
                    ),
                );
                return None;
            };
            if !spec.arity.allows(items.len()) {
                self.err(
                    location.clone(),
                    Some(&path),
                    format!(
                        "`{kind}` takes {}; found {}",
                        spec.arity.describe(),
                        items.len()
                    ),
                );
            }
            for (i, item) in items.iter().enumerate() {
                let cyp = join(&list_yp, &i.to_string());
                if let Some(c) = self.node(item, &cyp, &format!("{path}[{i}]")) {
                    node.children.push(c);
                }
            }
        }
        self.check_required(&spec, node, &location, &path, &attempted);
        self.check_structure(node, &path);
        Some(())
    }

    /// A decorator's parameters and its child.
    fn decorator_body(&mut self, at: &At<'_>, node: &mut NodeDoc) {
        let At {
            spec,
            kind,
            body,
            kind_yp,
            path,
            location,
        } = *at;
        let mut attempted = Vec::new();
        let long = body
            .and_then(Y::as_mapping)
            .filter(|m| m.contains_key("child"));
        let child = match (long, body) {
            (Some(m), _) => {
                attempted = self.params(&spec, m, &kind_yp, &path, node, &["child"]);
                m.get("child").map(|c| (c, join(&kind_yp, "child")))
            }
            (None, Some(b)) => Some((b, kind_yp.to_owned())),
            (None, None) => None,
        };
        match child {
            Some((c, cyp)) => {
                if let Some(c) = self.node(c, &cyp, &path) {
                    node.children.push(c);
                }
            }
            None => self.err(
                location.clone(),
                Some(&path),
                format!("`{kind}` needs exactly 1 child; found none"),
            ),
        }
        if long.is_none() && spec.ports.iter().any(PortSpec::required) {
            let names: Vec<&str> = spec
                .ports
                .iter()
                .filter(|p| p.required())
                .map(|p| p.name.as_str())
                .collect();
            self.err(
                location.clone(),
                Some(&path),
                format!(
                    "`{kind}` needs parameter `{}`: write `{kind}: {{{}: ..., child: ...}}`",
                    names[0], names[0]
                ),
            );
        } else {
            self.check_required(&spec, node, &location, &path, &attempted);
            self.check_structure(node, &path);
        }
    }

    fn call(&mut self, m: &serde_yaml::Mapping, yp: &str, prefix: &str) -> Option<NodeDoc> {
        let name_yp = join(yp, "subtree");
        let location = self.loc_value(&name_yp);
        let Some(name) = m.get("subtree").and_then(Y::as_str) else {
            let found = describe(m.get("subtree").unwrap_or(&Y::Null));
            self.err(
                location,
                Some(prefix),
                format!("`subtree` expects the name of a subtree; found {found}"),
            );
            return None;
        };
        let path = format!("{prefix}/{name}");
        let mut call = CallDoc {
            name: name.to_owned(),
            remaps: Vec::new(),
            autoremap: false,
        };
        for (k, v) in self.keys_of(m, yp, Some(&path)) {
            let kyp = join(yp, k);
            let vloc = self.loc_value(&kyp);
            match k {
                "subtree" => {}
                "_autoremap" => match v.as_bool() {
                    Some(b) => call.autoremap = b,
                    None => self.err(
                        vloc,
                        Some(&path),
                        format!("`_autoremap` expects a bool; found {}", describe(v)),
                    ),
                },
                key => {
                    if !matches!(reference(&format!("{{{key}}}")), Some(Ok(_))) {
                        let l = self.loc_key(&kyp);
                        self.err(
                            l,
                            Some(&path),
                            format!("`{key}` is not a valid port name: letters, digits and `_`"),
                        );
                        continue;
                    }
                    let value = match v.as_str().and_then(reference) {
                        Some(Ok(r)) => ParamValue::Ref(r.to_owned()),
                        Some(Err(msg)) => {
                            self.err(vloc, Some(&path), msg.to_string());
                            continue;
                        }
                        None => match infer(v) {
                            Some(val) => ParamValue::Literal(val),
                            None => {
                                let hint = unquoted_ref(v)
                                    .map(|r| {
                                        format!(
                                            "; an unquoted {{key}} is a YAML map, quote it: {r}"
                                        )
                                    })
                                    .unwrap_or_default();
                                self.err(vloc, Some(&path), format!("port `{key}` of subtree `{name}` expects a literal or a \"{{key}}\" reference; found {}{hint}", describe(v)));
                                continue;
                            }
                        },
                    };
                    call.remaps.push(ParamDoc {
                        name: key.to_owned(),
                        value,
                        location: vloc,
                    });
                }
            }
        }
        Some(NodeDoc {
            kind: "subtree".into(),
            location,
            path,
            params: Vec::new(),
            children: Vec::new(),
            call: Some(call),
        })
    }
}

/// Where a node is parsed: its kind's spec, its name, its body, and where it is (YAML path,
/// node path, location).
#[derive(Clone, Copy)]
struct At<'a> {
    spec: &'a KindSpec,
    kind: &'a str,
    body: Option<&'a Y>,
    kind_yp: &'a str,
    path: &'a str,
    location: &'a Location,
}
