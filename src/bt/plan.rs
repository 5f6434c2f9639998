//! A checked, expanded tree file: the [`Plan`], the flat list of node instances (pre-order)
//! with every port resolved to a literal or a blackboard slot, which `expand.rs` makes from a
//! parsed [`TreeDoc`](super::doc::TreeDoc) and its includes. Building a [`Tree`](super::Tree) from a plan cannot fail for
//! any reason the file could have caused, except a leaf constructor rejecting its arguments.

use std::path::PathBuf;
use std::sync::Arc;

use super::blackboard::Source;
use super::doc::{ParamValue, SubtreeDoc, TreeDoc};
use super::error::Location;
use super::registry::{Direction, NodeClass};
use super::value::{Value, ValueType};

/// One node instance of an expanded tree.
#[derive(Clone, Debug)]
pub struct PlanNode {
    /// Kind name.
    pub kind: String,
    /// Role.
    pub class: NodeClass,
    /// Name in paths and listings: the kind, or the subtree's name for a call.
    pub label: String,
    /// Unique path, e.g. `tree/sequence[1]/pick/descend`.
    pub path: String,
    /// Where the node is written.
    pub location: Location,
    /// Ports, resolved.
    pub params: Vec<PlanParam>,
    /// Pre-order indices of the children.
    pub children: Vec<u32>,
    /// For a subtree call: remapping as written (subtree key, caller's value).
    pub remaps: Vec<(String, ParamValue)>,
    /// A learned leaf, and which ([`KindSpec::learned`](super::KindSpec::learned)).
    pub learned: Option<super::Learned>,
}

impl PlanNode {
    /// The string literal written for port `port`, if one is (not a `{key}` of the blackboard).
    pub fn literal_str(&self, port: &str) -> Option<&str> {
        self.params
            .iter()
            .find(|p| p.name == port)
            .and_then(|p| match &p.written {
                ParamValue::Literal(Value::Str(s)) => Some(s.as_str()),
                _ => None,
            })
    }
}

/// One resolved port.
#[derive(Clone, Debug)]
pub struct PlanParam {
    /// Port name.
    pub name: String,
    /// Read or written.
    pub direction: Direction,
    /// Declared type.
    pub ty: ValueType,
    /// As written in the file (a literal, or `{key}` of the node's scope).
    pub written: ParamValue,
    pub(crate) source: Source,
}

/// A blackboard slot of the expanded tree.
#[derive(Clone, Debug)]
pub struct SlotInfo {
    /// Scoped name: a root key's plain name, else `<subtree instance path>:<key>`.
    pub name: String,
    /// Type, where a provider fixes it.
    pub ty: Option<ValueType>,
    /// Initial value from `blackboard:` or a literal remap.
    pub init: Option<Value>,
    pub(super) provided: bool,
}

/// A checked, expanded tree file, ready to build trees from (one per episode).
#[derive(Clone, Debug)]
pub struct Plan {
    /// The main file.
    pub file: Arc<PathBuf>,
    /// `task:` of the main file.
    pub task: Option<String>,
    /// `rate_hz:` of the main file.
    pub rate_hz: f64,
    /// `world:` of the main file.
    pub world: Option<serde_yaml::Value>,
    /// Node instances in pre-order; `nodes[0]` is the root.
    pub nodes: Vec<PlanNode>,
    /// Blackboard slots.
    pub slots: Vec<SlotInfo>,
    /// The main file's document, then every included one.
    pub docs: Vec<TreeDoc>,
}

impl Plan {
    /// The learned leaves (`policy`, `agent`), in pre-order.
    pub fn learned_leaves(&self) -> impl Iterator<Item = &PlanNode> {
        self.nodes.iter().filter(|n| n.learned.is_some())
    }

    /// The indices of the leaves an outside agent may fill (`agent`), in pre-order.
    pub fn agent_slots(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.nodes.len()).filter(|&i| self.nodes[i].learned == Some(super::Learned::Slot))
    }

    /// The string a root blackboard key starts with, if it starts with one.
    pub fn blackboard_string(&self, key: &str) -> Option<String> {
        self.slots
            .iter()
            .find(|s| s.name == key)
            .and_then(|s| match &s.init {
                Some(Value::Str(v)) => Some(v.clone()),
                _ => None,
            })
    }

    /// Line and column in the main file of a `world:` field, given as a dotted path (`osc.kp`,
    /// `zones[1].x`, as `serde_path_to_error` writes it); the nearest enclosing entry the file
    /// writes, else `world:` itself.
    pub fn world_location(&self, field: &str) -> Option<(usize, usize)> {
        let at = &self.docs.first()?.world_at;
        let mut path: Vec<String> = field
            .replace('[', ".")
            .replace(']', "")
            .split('.')
            .filter(|s| !s.is_empty() && *s != "?")
            .map(str::to_owned)
            .collect();
        loop {
            if let Some(p) = at.get(&path.join("/")) {
                return Some(*p);
            }
            path.pop()?;
        }
    }

    /// Subtree definitions of all files, by name.
    pub fn subtree(&self, name: &str) -> Option<&SubtreeDoc> {
        self.docs
            .iter()
            .flat_map(|d| &d.subtrees)
            .find(|s| s.name == name)
    }
}
