//! A tree file as parsed and checked against the registry, before subtrees are expanded: the
//! plain spec between YAML and a built tree.

use std::path::PathBuf;
use std::sync::Arc;

use super::error::Location;
use super::value::Value;

/// One tree file.
#[derive(Clone, Debug)]
pub struct TreeDoc {
    /// The file, as named.
    pub file: Arc<PathBuf>,
    /// `task:` — which world the tree runs in, if it names one.
    pub task: Option<String>,
    /// `rate_hz:` — control rate at which the tree is ticked. Default 20.
    pub rate_hz: f64,
    /// Where `rate_hz:` is written, if it is: a scene that ticks at another rate refuses it.
    pub rate_at: Option<Location>,
    /// `world:` — the world's parameters (scene, physics, controllers), read by the world, not
    /// by the engine.
    pub world: Option<serde_yaml::Value>,
    /// Line and column of `world:` (key `""`) and of every entry under it, by path (`osc/kp`),
    /// so the world's errors can point at the file.
    pub world_at: std::collections::HashMap<String, (usize, usize)>,
    /// `blackboard:` — initial values of root-scope keys.
    pub blackboard: Vec<BlackboardEntry>,
    /// `include:` — files whose subtrees this file may call, resolved against this file's folder.
    pub includes: Vec<(PathBuf, Location)>,
    /// `tree:` — the root node. Optional in a file that only provides subtrees.
    pub root: Option<NodeDoc>,
    /// `subtrees:` — named subtrees, in file order.
    pub subtrees: Vec<SubtreeDoc>,
}

/// An initial blackboard value.
#[derive(Clone, Debug)]
pub struct BlackboardEntry {
    /// Key.
    pub key: String,
    /// Value, with its type inferred from the YAML.
    pub value: Value,
    /// Where it is written.
    pub location: Location,
}

/// One node as written.
#[derive(Clone, Debug)]
pub struct NodeDoc {
    /// Kind name (`sequence`, `descend`, `subtree`).
    pub kind: String,
    /// Where the node's kind is written.
    pub location: Location,
    /// Path of the node inside its definition, e.g. `subtrees/pick/sequence[2]/grasp`.
    pub path: String,
    /// Parameters given, in file order.
    pub params: Vec<ParamDoc>,
    /// Children, for control nodes and decorators.
    pub children: Vec<NodeDoc>,
    /// For `kind == "subtree"`: the call.
    pub call: Option<CallDoc>,
}

/// A call of a named subtree.
#[derive(Clone, Debug)]
pub struct CallDoc {
    /// The subtree called.
    pub name: String,
    /// Port remapping: the subtree's key, and a literal or a `{key}` of the caller's scope.
    pub remaps: Vec<ParamDoc>,
    /// `_autoremap: true`: keys the subtree uses and the call does not remap are shared with the
    /// caller's scope under the same name.
    pub autoremap: bool,
}

/// One parameter (port) as written.
#[derive(Clone, Debug)]
pub struct ParamDoc {
    /// Port name.
    pub name: String,
    /// Literal or reference.
    pub value: ParamValue,
    /// Where the value is written.
    pub location: Location,
}

/// A parameter's value.
#[derive(Clone, Debug, PartialEq)]
pub enum ParamValue {
    /// A literal, already converted to the port's declared type.
    Literal(Value),
    /// A `{key}` reference to the blackboard of the enclosing scope.
    Ref(String),
}

impl std::fmt::Display for ParamValue {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ParamValue::Literal(v) => write!(f, "{v}"),
            ParamValue::Ref(k) => write!(f, "{{{k}}}"),
        }
    }
}

/// A named subtree.
#[derive(Clone, Debug)]
pub struct SubtreeDoc {
    /// Name, unique across a tree file and its includes.
    pub name: String,
    /// Where its name is written.
    pub location: Location,
    /// Its root.
    pub root: NodeDoc,
    /// `ports:` of the long form (`name: { ports: {...}, tree: node }`): each port's default,
    /// the literal a call that does not remap it gets.
    pub defaults: Vec<BlackboardEntry>,
}
