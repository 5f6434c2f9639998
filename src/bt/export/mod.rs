//! Views of a planned tree for people and other tools: indented text, Graphviz, and
//! BehaviorTree.CPP 4 XML (which Groot2 opens).

mod btcpp;
mod dot;
mod manifest;
mod show;

pub use btcpp::{XmlFlavor, btcpp_xml};
pub use dot::dot;
pub use manifest::{manifest_json, manifest_text};
pub use show::show;

use super::plan::PlanNode;

/// The ports of a node as `name=value` (values as written), and a subtree call's remaps as
/// `key=value`.
pub(crate) fn port_list(n: &PlanNode) -> Vec<(String, String)> {
    if !n.remaps.is_empty() {
        return n
            .remaps
            .iter()
            .map(|(k, v)| (k.clone(), v.to_string()))
            .collect();
    }
    n.params
        .iter()
        .map(|p| (p.name.clone(), p.written.to_string()))
        .collect()
}
