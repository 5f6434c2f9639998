//! The names of world things (objects, regions) a tree's ports give, resolved at load: a
//! literal, or a blackboard key with an initial value. The world checks them against its scene
//! ([`Plan::names_used`]); the engine only reads which ports name what.

use super::blackboard::Source;
use super::error::Location;
use super::kind::Names;
use super::plan::Plan;
use super::registry::Registry;
use super::value::Value;

/// One name a port gives.
#[derive(Clone, Debug, PartialEq)]
pub struct NameUse {
    /// The name.
    pub name: String,
    /// What it must name.
    pub what: Names,
    /// The port.
    pub port: String,
    /// The blackboard key it came through, if not a literal.
    pub key: Option<String>,
    /// The node's path.
    pub node_path: String,
    /// Where the node is written.
    pub location: Location,
}

impl Plan {
    /// Every name a port that names a world thing gives, where it is known at load (a literal,
    /// or a key with an initial value); names written later by another node's output are left
    /// for the run.
    pub fn names_used<C>(&self, registry: &Registry<C>) -> Vec<NameUse> {
        let mut out = Vec::new();
        for node in &self.nodes {
            let Some(spec) = registry.kind(&node.kind) else {
                continue;
            };
            for p in &node.params {
                let Some(what) = spec.find_port(&p.name).and_then(|s| s.names) else {
                    continue;
                };
                let (name, key) = match &p.source {
                    Source::Literal(Value::Str(s)) => (s.clone(), None),
                    Source::Slot(id) => match self.slots.get(id.0 as usize) {
                        Some(slot) => match &slot.init {
                            Some(Value::Str(s)) => (s.clone(), Some(slot.name.clone())),
                            _ => continue,
                        },
                        None => continue,
                    },
                    _ => continue,
                };
                if name.is_empty() {
                    continue;
                }
                out.push(NameUse {
                    name,
                    what,
                    port: p.name.clone(),
                    key,
                    node_path: node.path.clone(),
                    location: node.location.clone(),
                });
            }
        }
        out
    }
}
