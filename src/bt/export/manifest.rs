//! The registry as a manifest: every node kind with its class, children and ports, as text
//! (`run-tree nodes`) and as JSON (`run-tree nodes --json`, for editors and tools).

use crate::bt::{Direction, KindSpec};

/// One kind a line, then its ports, as `run-tree nodes` prints them.
pub fn manifest_text<'a>(kinds: impl IntoIterator<Item = &'a KindSpec>) -> String {
    let mut out = String::new();
    for k in kinds {
        out.push_str(&format!(
            "{}  [{}, {}]  {}\n",
            k.name,
            k.class.as_str(),
            k.arity.describe(),
            k.description
        ));
        for p in &k.ports {
            let dir = if p.direction == Direction::In {
                "in "
            } else {
                "out"
            };
            let req = match &p.default {
                Some(d) => format!("default {d}"),
                None => "required".into(),
            };
            out.push_str(&format!(
                "    {dir} {:<10} {:<7} {:<14} {}\n",
                p.name,
                p.ty.name(),
                req,
                p.description
            ));
        }
    }
    out.push_str("subtree  [subtree call]  `subtree: NAME` with `key: value` remaps and optional `_autoremap: true`\n");
    out
}

/// The manifest as JSON: `{"nodes": [{name, class, children, description, ports: [...]}]}`.
pub fn manifest_json<'a>(kinds: impl IntoIterator<Item = &'a KindSpec>) -> serde_json::Value {
    let kinds: Vec<serde_json::Value> = kinds
        .into_iter()
        .map(|k| {
            let ports: Vec<serde_json::Value> = k
                .ports
                .iter()
                .map(|p| serde_json::json!({"name": p.name, "type": p.ty.name(), "direction": p.direction, "required": p.required(), "default": p.default.as_ref().map(|d| d.to_string()), "description": p.description}))
                .collect();
            serde_json::json!({"name": k.name, "class": k.class, "children": k.arity.describe(), "description": k.description, "ports": ports})
        })
        .collect();
    serde_json::json!({ "nodes": kinds })
}
