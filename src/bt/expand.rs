//! Subtree expansion: a parsed [`TreeDoc`] and its includes become the flat, checked list of
//! node instances (pre-order) of a [`Plan`](super::Plan), each subtree call in its own scope,
//! every port resolved to a literal or a blackboard slot, every reference, type and remap
//! checked.

use std::collections::{HashMap, HashSet};

use super::blackboard::{SlotId, Source};
use super::doc::{CallDoc, NodeDoc, ParamValue, SubtreeDoc, TreeDoc};
use super::error::{LoadError, Location};
use super::plan::{PlanNode, PlanParam, SlotInfo};
use super::registry::{Arity, Direction, KindSpec, NodeClass, suggest};
use super::value::{Value, ValueType};
use super::yaml::parse::Kinds;

/// A subtree on the recursion check's depth-first stack: its name, the subtree calls it makes
/// (name and where), and the next call to follow.
type CallFrame<'a> = (&'a str, Vec<(&'a str, &'a Location)>, usize);

struct Scope {
    keys: HashMap<String, SlotId>,
    parent: Option<usize>,
    autoremap: bool,
    prefix: String,
    used: HashSet<String>,
}

struct Read {
    slot: SlotId,
    ty: ValueType,
    key: String,
    port: String,
    kind: String,
    location: Location,
    path: String,
}

pub(crate) struct Expander<'a> {
    kinds: &'a dyn Kinds,
    defs: HashMap<&'a str, &'a SubtreeDoc>,
    max_nodes: usize,
    nodes: Vec<PlanNode>,
    slots: Vec<SlotInfo>,
    slot_origin: Vec<Option<Location>>,
    scopes: Vec<Scope>,
    reads: Vec<Read>,
    errors: Vec<LoadError>,
    over_budget: bool,
}

fn label(n: &NodeDoc) -> &str {
    n.call.as_ref().map_or(n.kind.as_str(), |c| c.name.as_str())
}

fn err(errors: &mut Vec<LoadError>, location: &Location, path: &str, message: String) {
    errors.push(LoadError {
        location: location.clone(),
        node_path: Some(path.to_owned()),
        message,
    });
}

/// Subtree names called anywhere below `n`, with the call's location.
fn calls<'a>(n: &'a NodeDoc, out: &mut Vec<(&'a str, &'a Location)>) {
    if let Some(c) = &n.call {
        out.push((&c.name, &n.location));
    }
    for c in &n.children {
        calls(c, out);
    }
}

impl<'a> Expander<'a> {
    pub(crate) fn new(
        kinds: &'a dyn Kinds,
        docs: &'a [TreeDoc],
        max_nodes: usize,
    ) -> (Expander<'a>, Vec<LoadError>) {
        let mut errors = Vec::new();
        let mut defs: HashMap<&str, &SubtreeDoc> = HashMap::new();
        for d in docs.iter().flat_map(|d| &d.subtrees) {
            if let Some(first) = defs.get(d.name.as_str()) {
                errors.push(LoadError {
                    location: d.location.clone(),
                    node_path: None,
                    message: format!(
                        "duplicate subtree `{}`; first defined at {}",
                        d.name, first.location
                    ),
                });
            } else {
                defs.insert(&d.name, d);
            }
        }
        let ex = Expander {
            kinds,
            defs,
            max_nodes,
            nodes: Vec::new(),
            slots: Vec::new(),
            slot_origin: Vec::new(),
            scopes: Vec::new(),
            reads: Vec::new(),
            errors: Vec::new(),
            over_budget: false,
        };
        (ex, errors)
    }

    /// Reports every cycle of subtree calls (`a -> b -> a`), reachable from the root or not.
    pub(crate) fn check_recursion(&mut self) -> bool {
        let mut names: Vec<&str> = self.defs.keys().copied().collect();
        names.sort_unstable();
        // 0 unvisited, 1 on the stack, 2 done.
        let mut color: HashMap<&str, u8> = HashMap::new();
        let mut found = false;
        for start in names {
            if color.get(start).copied().unwrap_or(0) != 0 {
                continue;
            }
            let mut stack: Vec<CallFrame<'_>> = Vec::new();
            let mut cs = Vec::new();
            calls(&self.defs[start].root, &mut cs);
            color.insert(start, 1);
            stack.push((start, cs, 0));
            while let Some((name, cs, i)) = stack.last_mut() {
                if *i == cs.len() {
                    color.insert(name, 2);
                    stack.pop();
                    continue;
                }
                let (callee, loc) = cs[*i];
                *i += 1;
                match color.get(callee).copied().unwrap_or(0) {
                    1 => {
                        let at = stack.iter().position(|(n, ..)| *n == callee).unwrap_or(0);
                        let mut cycle: Vec<&str> = stack[at..].iter().map(|(n, ..)| *n).collect();
                        cycle.push(callee);
                        let caller_path =
                            format!("subtrees/{}", stack.last().map(|s| s.0).unwrap_or(""));
                        err(
                            &mut self.errors,
                            loc,
                            &caller_path,
                            format!("subtree recursion: {}", cycle.join(" -> ")),
                        );
                        found = true;
                    }
                    0 if self.defs.contains_key(callee) => {
                        let mut next = Vec::new();
                        calls(&self.defs[callee].root, &mut next);
                        color.insert(callee, 1);
                        stack.push((callee, next, 0));
                    }
                    _ => {}
                }
            }
        }
        found
    }

    fn new_slot(
        &mut self,
        name: String,
        ty: Option<ValueType>,
        init: Option<Value>,
        origin: Option<Location>,
    ) -> SlotId {
        let id = SlotId(self.slots.len() as u32);
        let provided = init.is_some() || origin.is_some();
        self.slots.push(SlotInfo {
            name,
            ty,
            init,
            provided,
        });
        self.slot_origin.push(origin);
        id
    }

    /// The slot `key` names in `scope`, created there if no scope provides it.
    fn key(&mut self, scope: usize, key: &str) -> SlotId {
        self.scopes[scope].used.insert(key.to_owned());
        if let Some(s) = self.scopes[scope].keys.get(key) {
            return *s;
        }
        let s = match (self.scopes[scope].autoremap, self.scopes[scope].parent) {
            (true, Some(p)) => self.key(p, key),
            _ => {
                let name = format!("{}{key}", self.scopes[scope].prefix);
                self.new_slot(name, None, None, None)
            }
        };
        self.scopes[scope].keys.insert(key.to_owned(), s);
        s
    }

    /// Records a writer of `slot` with type `ty`, checking it agrees with earlier providers.
    fn provide(&mut self, slot: SlotId, ty: ValueType, at: &Location, path: &str, what: &str) {
        let i = slot.index();
        match self.slots[i].ty {
            Some(t) if !t.accepts(ty) && !ty.accepts(t) => {
                let origin = self.slot_origin[i]
                    .as_ref()
                    .map(|l| format!(" (set at {l})"))
                    .unwrap_or_default();
                let msg = format!(
                    "{what} writes a {ty} to blackboard key `{}`, which holds a {t}{origin}",
                    self.slots[i].name
                );
                err(&mut self.errors, at, path, msg);
            }
            Some(_) => {}
            None => {
                self.slots[i].ty = Some(ty);
                self.slot_origin[i] = Some(at.clone());
            }
        }
        self.slots[i].provided = true;
    }

    /// Expands the main file: the root scope holds `blackboard:` and the world's keys.
    pub(crate) fn expand_root(&mut self, main: &'a TreeDoc, external: &[(String, ValueType)]) {
        self.scopes.push(Scope {
            keys: HashMap::new(),
            parent: None,
            autoremap: false,
            prefix: String::new(),
            used: HashSet::new(),
        });
        for (k, t) in external {
            let s = self.new_slot(k.clone(), Some(*t), None, None);
            self.slots[s.index()].provided = true;
            self.scopes[0].keys.insert(k.clone(), s);
        }
        for e in &main.blackboard {
            let s = self.key(0, &e.key);
            let what = format!("`blackboard: {}`", e.key);
            self.provide(s, e.value.ty(), &e.location, "blackboard", &what);
            self.slots[s.index()].init = Some(e.value.clone());
        }
        if let Some(root) = &main.root {
            let path = format!("tree/{}", label(root));
            self.node(root, 0, path);
        }
    }

    fn node(&mut self, doc: &'a NodeDoc, scope: usize, path: String) -> Option<u32> {
        if self.nodes.len() >= self.max_nodes {
            if !self.over_budget {
                self.over_budget = true;
                let m = format!(
                    "the tree expands to more than {} nodes (subtrees called many times over?)",
                    self.max_nodes
                );
                err(&mut self.errors, &doc.location, &path, m);
            }
            return None;
        }
        let id = self.nodes.len() as u32;
        if let Some(call) = &doc.call {
            return self.subtree_call(doc, call, id, scope, path);
        }
        let spec = self
            .kinds
            .kind(&doc.kind)
            .expect("parsed nodes have registered kinds")
            .clone();
        let params = self.params(doc, &spec, scope, &path);
        self.nodes.push(PlanNode {
            kind: doc.kind.clone(),
            class: spec.class,
            learned: spec.learned,
            label: doc.kind.clone(),
            path: path.clone(),
            location: doc.location.clone(),
            params,
            children: Vec::new(),
            remaps: Vec::new(),
        });
        let indexed = matches!(spec.arity, Arity::AtLeast(_) | Arity::Between(..));
        for (i, c) in doc.children.iter().enumerate() {
            let cpath = if indexed {
                format!("{path}[{i}]/{}", label(c))
            } else {
                format!("{path}/{}", label(c))
            };
            if let Some(cid) = self.node(c, scope, cpath) {
                self.nodes[id as usize].children.push(cid);
            }
        }
        Some(id)
    }

    /// A subtree call at node `id`: the call's node, its scope with the remapped ports, the
    /// subtree's root under it, and the remaps the subtree never uses refused.
    fn subtree_call(
        &mut self,
        doc: &'a NodeDoc,
        call: &'a CallDoc,
        id: u32,
        scope: usize,
        path: String,
    ) -> Option<u32> {
        let Some(def) = self.defs.get(call.name.as_str()).copied() else {
            let mut names: Vec<&str> = self.defs.keys().copied().collect();
            names.sort_unstable();
            let hint = suggest(&call.name, names.iter().copied())
                .map(|s| format!("; did you mean `{s}`?"))
                .unwrap_or_default();
            let m = format!("undefined subtree `{}`{hint}", call.name);
            err(&mut self.errors, &doc.location, &path, m);
            return None;
        };
        self.nodes.push(PlanNode {
            kind: "subtree".into(),
            class: NodeClass::SubTree,
            learned: None,
            label: call.name.clone(),
            path: path.clone(),
            location: doc.location.clone(),
            params: Vec::new(),
            children: Vec::new(),
            // A default is the call's literal remap of a port it leaves out, as an export
            // writes it.
            remaps: (call.remaps.iter())
                .map(|r| (r.name.clone(), r.value.clone()))
                .chain(
                    (def.defaults.iter())
                        .filter(|d| !call.remaps.iter().any(|r| r.name == d.key))
                        .map(|d| (d.key.clone(), ParamValue::Literal(d.value.clone()))),
                )
                .collect(),
        });
        let child_scope = self.scopes.len();
        self.scopes.push(Scope {
            keys: HashMap::new(),
            parent: Some(scope),
            autoremap: call.autoremap,
            prefix: format!("{path}:"),
            used: HashSet::new(),
        });
        for r in &call.remaps {
            let s = match &r.value {
                ParamValue::Ref(k) => self.key(scope, k),
                ParamValue::Literal(v) => {
                    let name = format!("{path}:{}", r.name);
                    self.new_slot(
                        name,
                        Some(v.ty()),
                        Some(v.clone()),
                        Some(r.location.clone()),
                    )
                }
            };
            self.scopes[child_scope].keys.insert(r.name.clone(), s);
        }
        for d in &def.defaults {
            if call.remaps.iter().any(|r| r.name == d.key) {
                continue;
            }
            let name = format!("{path}:{}", d.key);
            let s = self.new_slot(
                name,
                Some(d.value.ty()),
                Some(d.value.clone()),
                Some(d.location.clone()),
            );
            self.scopes[child_scope].keys.insert(d.key.clone(), s);
        }
        let root_path = format!("{path}/{}", label(&def.root));
        if let Some(c) = self.node(&def.root, child_scope, root_path) {
            self.nodes[id as usize].children.push(c);
        }
        self.unused_remaps(call, child_scope, &path);
        let unused: Vec<_> = (def.defaults.iter())
            .filter(|d| !self.scopes[child_scope].used.contains(&d.key))
            .map(|d| (d.location.clone(), d.key.clone()))
            .collect();
        for (l, k) in unused {
            let m = format!(
                "subtree `{}` declares port `{k}`, which it never uses",
                call.name
            );
            if !self
                .errors
                .iter()
                .any(|e| e.location == l && e.message == m)
            {
                err(&mut self.errors, &l, &path, m);
            }
        }
        Some(id)
    }

    /// Refuses the remaps of `call` that its subtree (scope `child_scope`) never reads or writes.
    fn unused_remaps(&mut self, call: &CallDoc, child_scope: usize, path: &str) {
        let used = &self.scopes[child_scope].used;
        let mut used_sorted: Vec<&str> = used.iter().map(String::as_str).collect();
        used_sorted.sort_unstable();
        let mut unused = Vec::new();
        for r in &call.remaps {
            if !used.contains(&r.name) {
                let hint = suggest(&r.name, used_sorted.iter().copied())
                    .map(|s| format!("; did you mean `{s}`?"))
                    .unwrap_or_default();
                unused.push((
                    r.location.clone(),
                    format!(
                        "subtree `{}` has no port `{}`{hint} (it uses: {})",
                        call.name,
                        r.name,
                        if used_sorted.is_empty() {
                            "none".to_owned()
                        } else {
                            used_sorted.join(", ")
                        }
                    ),
                ));
            }
        }
        for (l, m) in unused {
            err(&mut self.errors, &l, path, m);
        }
    }

    /// A node's parameters, each a literal or a blackboard slot, reads and writes noted.
    fn params(
        &mut self,
        doc: &'a NodeDoc,
        spec: &KindSpec,
        scope: usize,
        path: &str,
    ) -> Vec<PlanParam> {
        let mut params = Vec::with_capacity(doc.params.len());
        for p in &doc.params {
            let Some(port) = spec.find_port(&p.name) else {
                continue;
            };
            let source = match &p.value {
                ParamValue::Literal(v) => {
                    Source::Literal(v.coerce(port.ty).unwrap_or_else(|| v.clone()))
                }
                ParamValue::Ref(k) => {
                    let s = self.key(scope, k);
                    match port.direction {
                        Direction::In => self.reads.push(Read {
                            slot: s,
                            ty: port.ty,
                            key: k.clone(),
                            port: p.name.clone(),
                            kind: doc.kind.clone(),
                            location: p.location.clone(),
                            path: path.to_owned(),
                        }),
                        Direction::Out => {
                            let what = format!("output port `{}` of `{}`", p.name, doc.kind);
                            self.provide(s, port.ty, &p.location, path, &what);
                        }
                    }
                    Source::Slot(s)
                }
            };
            params.push(PlanParam {
                name: p.name.clone(),
                direction: port.direction,
                ty: port.ty,
                written: p.value.clone(),
                source,
            });
        }
        params
    }

    /// Checks every read against its providers and returns the plan's parts.
    pub(crate) fn finish(mut self) -> (Vec<PlanNode>, Vec<SlotInfo>, Vec<LoadError>) {
        for r in std::mem::take(&mut self.reads) {
            let slot = &self.slots[r.slot.index()];
            if !slot.provided {
                let m = format!(
                    "parameter `{}` of `{}` reads blackboard key `{{{}}}`, which nothing provides (not in `blackboard:`, not remapped by a subtree call, not written by any output port)",
                    r.port, r.kind, r.key
                );
                err(&mut self.errors, &r.location, &r.path, m);
            } else if let Some(t) = slot.ty.filter(|t| !r.ty.accepts(*t)) {
                let origin = self.slot_origin[r.slot.index()]
                    .as_ref()
                    .map(|l| format!(" (set at {l})"))
                    .unwrap_or_default();
                let m = format!(
                    "parameter `{}` of `{}` expects a {}, but blackboard key `{{{}}}` holds a {t}{origin}",
                    r.port, r.kind, r.ty, r.key
                );
                err(&mut self.errors, &r.location, &r.path, m);
            }
        }
        (self.nodes, self.slots, self.errors)
    }
}
