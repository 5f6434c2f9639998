//! A node of a tree file → [`NodeDoc`]: its head (a kind's name, or a map with one key), then
//! by its kind's class a leaf's parameters, a control node's children or a decorator's child;
//! and subtree calls with their remaps. Ports are checked in `check.rs`.

use serde_yaml::Value as Y;

use super::literal::{describe, infer};
use super::parse::{Parser, reference, unquoted_ref};
use super::spans::join;
use crate::bt::doc::{CallDoc, NodeDoc, ParamDoc, ParamValue};
use crate::bt::error::Location;
use crate::bt::registry::{KindSpec, NodeClass, PortSpec};

impl Parser<'_> {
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
            Some(Y::Mapping(m)) => attempted = self.params(spec, m, kind_yp, path, node, &[]),
            Some(other) => {
                let l = self.loc_value(kind_yp);
                self.err(
                    l,
                    Some(path),
                    format!(
                        "`{kind}` is a leaf and takes a map of parameters; found {}",
                        describe(other)
                    ),
                );
                return None;
            }
        }
        self.check_required(spec, node, location, path, &attempted);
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
                attempted = self.params(spec, m, kind_yp, path, node, &["children"]);
                match m.get("children") {
                    Some(c) => Some((c, join(kind_yp, "children"))),
                    None => {
                        self.err(
                            location.clone(),
                            Some(path),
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
                    Some(path),
                    format!("`{kind}` needs {}; found none", spec.arity.describe()),
                );
                None
            }
            Some(other) => {
                let l = self.loc_value(kind_yp);
                self.err(
                    l,
                    Some(path),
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
                    Some(path),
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
                    Some(path),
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
        self.check_required(spec, node, location, path, &attempted);
        self.check_structure(node, path);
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
                attempted = self.params(spec, m, kind_yp, path, node, &["child"]);
                m.get("child").map(|c| (c, join(kind_yp, "child")))
            }
            (None, Some(b)) => Some((b, kind_yp.to_owned())),
            (None, None) => None,
        };
        match child {
            Some((c, cyp)) => {
                if let Some(c) = self.node(c, &cyp, path) {
                    node.children.push(c);
                }
            }
            None => self.err(
                location.clone(),
                Some(path),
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
                Some(path),
                format!(
                    "`{kind}` needs parameter `{}`: write `{kind}: {{{}: ..., child: ...}}`",
                    names[0], names[0]
                ),
            );
        } else {
            self.check_required(spec, node, location, path, &attempted);
            self.check_structure(node, path);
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
