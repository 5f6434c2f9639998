//! BehaviorTree.CPP 4 XML: `<root BTCPP_format="4">`, one `<BehaviorTree>` per tree, and a
//! `<TreeNodesModel>` declaring every leaf kind used with its ports, so Groot2 and other BT.CPP
//! tools open arbor's trees. Built-in kinds map to BT.CPP's own nodes and parameter names
//! (`retry n` → `RetryUntilSuccessful num_attempts`, `timeout seconds` → `Timeout msec`, …).
//! Subtree definitions no tree calls are not written.
//!
//! Two things BT.CPP holds differently are carried over: a duration read from the blackboard
//! (`wait: { seconds: "{pause}" }`, seconds in arbor, `Sleep msec` in BT.CPP) is written as the
//! literal milliseconds when its key is constant — set in `blackboard:` (or a literal remap) and
//! written by no node — and the `blackboard:` initial values are set by a `Script` node that runs
//! first (the main tree becomes `Sequence[Script, root]`; the log-header flavour, whose `_uid`s
//! must be arbor's node indices, has no Script).

use std::collections::BTreeSet;
use std::fmt::Write as _;

use crate::bt::blackboard::Source;
use crate::bt::doc::ParamValue;
use crate::bt::plan::{Plan, PlanNode, PlanParam};
use crate::bt::registry::{Direction, NodeClass, Registry};
use crate::bt::value::Value;

/// What the XML is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum XmlFlavor {
    /// A tree file for BT.CPP and Groot2: each subtree definition once.
    Export,
    /// The header of a Groot2 log: every node carries `_uid` (pre-order index + 1) and
    /// `_fullpath`, and every subtree instance is its own `<BehaviorTree>`.
    LogHeader,
}

fn esc(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&apos;"),
            c => o.push(c),
        }
    }
    o
}

/// BT.CPP writes vectors as `a;b;c`.
fn attr_value(v: &ParamValue) -> String {
    match v {
        ParamValue::Ref(k) => format!("{{{k}}}"),
        ParamValue::Literal(Value::Vec3(x)) => x
            .iter()
            .map(|f| format!("{f:?}"))
            .collect::<Vec<_>>()
            .join(";"),
        ParamValue::Literal(Value::List(x)) => x
            .iter()
            .map(|f| format!("{f:?}"))
            .collect::<Vec<_>>()
            .join(";"),
        ParamValue::Literal(v) => v.to_string(),
    }
}

/// BT.CPP's name and scale for a built-in kind's parameter.
fn builtin_attr(kind: &str, param: &str) -> Option<(&'static str, f64)> {
    Some(match (kind, param) {
        ("parallel", "success") => ("success_count", 1.0),
        ("parallel", "failure") => ("failure_count", 1.0),
        ("retry", "n") => ("num_attempts", 1.0),
        ("repeat", "n") => ("num_cycles", 1.0),
        ("timeout", "seconds") => ("msec", 1000.0),
        ("delay", "seconds") => ("delay_msec", 1000.0),
        ("wait", "seconds") => ("msec", 1000.0),
        _ => return None,
    })
}

fn builtin_leaf_id(kind: &str) -> Option<&'static str> {
    Some(match kind {
        "always_success" => "AlwaysSuccess",
        "always_failure" => "AlwaysFailure",
        "wait" => "Sleep",
        _ => return None,
    })
}

struct Writer<'a, C> {
    plan: &'a Plan,
    registry: &'a Registry<C>,
    flavor: XmlFlavor,
    out: String,
    /// Subtree instances still to write, in pre-order.
    pending: Vec<u32>,
    /// How many instances the tree being written stands for: an export writes a subtree
    /// definition once for all of them.
    instances: usize,
}

impl<C> Writer<'_, C> {
    fn element(&self, n: &PlanNode) -> String {
        match n.class {
            NodeClass::SubTree => "SubTree".into(),
            _ => builtin_leaf_id(&n.kind)
                .map(str::to_owned)
                .or_else(|| self.registry.kind(&n.kind).map(|k| k.btcpp_id.clone()))
                .unwrap_or_else(|| crate::bt::registry::camel_case(&n.kind)),
        }
    }

    fn node(&mut self, id: u32, depth: usize) {
        let n = &self.plan.nodes[id as usize];
        let el = self.element(n);
        let pad = "  ".repeat(depth);
        let mut attrs = String::new();
        if n.class == NodeClass::SubTree {
            let _ = write!(attrs, " ID=\"{}\"", esc(&n.label));
            for (k, v) in &n.remaps {
                let _ = write!(attrs, " {}=\"{}\"", k, esc(&attr_value(v)));
            }
            if n.remaps.is_empty() {
                attrs.push_str(" _autoremap=\"true\"");
            }
        } else {
            for p in &n.params {
                let (name, scale) =
                    builtin_attr(&n.kind, &p.name).unwrap_or((p.name.as_str(), 1.0));
                let literal = match (&p.written, scale) {
                    (ParamValue::Ref(_), s) if s != 1.0 => self.constant(p),
                    (ParamValue::Literal(v), _) => Some(v.clone()),
                    _ => None,
                };
                let v = match (literal, scale) {
                    (Some(Value::Float(x)), s) if s != 1.0 => {
                        format!("{}", (x * s).round() as i64)
                    }
                    (Some(Value::Int(x)), s) if s != 1.0 => {
                        format!("{}", (x as f64 * s).round() as i64)
                    }
                    _ => attr_value(&p.written),
                };
                let _ = write!(attrs, " {}=\"{}\"", name, esc(&v));
            }
            if n.kind == "run_once" {
                // arbor's run_once returns its child's result for the life of the tree; BT.CPP's
                // returns Skipped unless told otherwise.
                attrs.push_str(" then_skip=\"false\"");
            }
        }
        if self.flavor == XmlFlavor::LogHeader {
            let _ = write!(attrs, " _uid=\"{}\" _fullpath=\"{}\"", id + 1, esc(&n.path));
        }
        let leafish = n.children.is_empty() || n.class == NodeClass::SubTree;
        if leafish {
            let _ = writeln!(self.out, "{pad}<{el}{attrs}/>");
            if n.class == NodeClass::SubTree {
                self.pending.push(id);
            }
            return;
        }
        let _ = writeln!(self.out, "{pad}<{el}{attrs}>");
        for c in n.children.clone() {
            self.node(c, depth + 1);
        }
        let _ = writeln!(self.out, "{pad}</{el}>");
    }

    /// The value a `{key}` input reads throughout the run, if its slot has an initial value and
    /// no node writes it.
    fn constant(&self, p: &PlanParam) -> Option<Value> {
        let Source::Slot(slot) = p.source else {
            return None;
        };
        if self.instances > 1 {
            // One definition for several calls: a key may hold something else in each.
            return None;
        }
        let written = self.plan.nodes.iter().flat_map(|n| &n.params).any(|q| {
            q.direction == Direction::Out && matches!(q.source, Source::Slot(s) if s == slot)
        });
        if written {
            return None;
        }
        self.plan.slots.get(slot.index())?.init.clone()
    }

    /// `key:=value; …` for every root blackboard key with an initial value, in BT.CPP's script.
    fn initial_script(&self) -> Option<String> {
        let sets: Vec<String> = self
            .plan
            .slots
            .iter()
            .filter(|s| !s.name.contains(':'))
            .filter_map(|s| {
                let v = s.init.as_ref()?;
                let lit = match v {
                    Value::Str(x) => format!("'{}'", x.replace('\'', "")),
                    Value::Bool(b) => b.to_string(),
                    Value::Int(i) => i.to_string(),
                    Value::Float(f) => format!("{f:?}"),
                    // BT.CPP has no vector literal: the string its ports convert from.
                    v => format!("'{}'", attr_value(&ParamValue::Literal(v.clone()))),
                };
                Some(format!("{}:={lit}", s.name))
            })
            .collect();
        (!sets.is_empty()).then(|| sets.join("; "))
    }

    fn tree(&mut self, id: &str, fullpath: Option<&str>, root: u32) {
        let fp = fullpath
            .map(|p| format!(" _fullpath=\"{}\"", esc(p)))
            .unwrap_or_default();
        let _ = writeln!(self.out, "  <BehaviorTree ID=\"{}\"{fp}>", esc(id));
        self.instances = match (root, self.flavor) {
            (0, _) | (_, XmlFlavor::LogHeader) => 1,
            _ => self
                .plan
                .nodes
                .iter()
                .filter(|n| n.class == NodeClass::SubTree && n.label == id)
                .count(),
        };
        let script = (root == 0 && self.flavor == XmlFlavor::Export)
            .then(|| self.initial_script())
            .flatten();
        match script {
            Some(code) => {
                let _ = writeln!(self.out, "    <Sequence>");
                let _ = writeln!(self.out, "      <Script code=\"{}\"/>", esc(&code));
                self.node(root, 3);
                let _ = writeln!(self.out, "    </Sequence>");
            }
            None => self.node(root, 2),
        }
        let _ = writeln!(self.out, "  </BehaviorTree>");
    }
}

/// The plan as BehaviorTree.CPP 4 XML. The main tree is `MainTree`; each subtree keeps its name.
pub fn btcpp_xml<C>(plan: &Plan, registry: &Registry<C>, flavor: XmlFlavor) -> String {
    let mut w = Writer {
        plan,
        registry,
        flavor,
        out: String::new(),
        pending: Vec::new(),
        instances: 1,
    };
    w.out.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<root BTCPP_format=\"4\" main_tree_to_execute=\"MainTree\">\n");
    w.tree(
        "MainTree",
        (flavor == XmlFlavor::LogHeader).then_some(""),
        0,
    );
    let mut written: BTreeSet<String> = BTreeSet::new();
    let mut next = 0;
    while next < w.pending.len() {
        let call = w.pending[next];
        next += 1;
        let n = &plan.nodes[call as usize];
        if flavor == XmlFlavor::Export && !written.insert(n.label.clone()) {
            continue;
        }
        let (label, path, root) = (n.label.clone(), n.path.clone(), n.children[0]);
        w.tree(
            &label,
            (flavor == XmlFlavor::LogHeader).then_some(path.as_str()),
            root,
        );
    }
    // Models of every non-built-in leaf kind used, and of every chooser kind (a custom control).
    let used: BTreeSet<&str> = plan
        .nodes
        .iter()
        .filter(|n| {
            matches!(n.class, NodeClass::Action | NodeClass::Condition)
                || registry.chooser(&n.kind).is_some()
        })
        .map(|n| n.kind.as_str())
        .collect();
    w.out.push_str("  <TreeNodesModel>\n");
    let mut models: Vec<_> = used
        .iter()
        .filter(|k| builtin_leaf_id(k).is_none())
        .filter_map(|k| registry.kind(k))
        .collect();
    models.sort_by(|a, b| a.btcpp_id.cmp(&b.btcpp_id));
    for k in models {
        let _ = writeln!(
            w.out,
            "    <{} ID=\"{}\">",
            k.class.btcpp_name(),
            esc(&k.btcpp_id)
        );
        for p in &k.ports {
            let tag = if p.direction == Direction::In {
                "input_port"
            } else {
                "output_port"
            };
            let default = p
                .default
                .as_ref()
                .map(|d| {
                    format!(
                        " default=\"{}\"",
                        esc(&attr_value(&ParamValue::Literal(d.clone())))
                    )
                })
                .unwrap_or_default();
            let _ = writeln!(
                w.out,
                "      <{tag} name=\"{}\" type=\"{}\"{default}>{}</{tag}>",
                esc(&p.name),
                esc(p.ty.btcpp_name()),
                esc(&p.description)
            );
        }
        let _ = writeln!(w.out, "    </{}>", k.class.btcpp_name());
    }
    for name in written.iter().filter(|_| flavor == XmlFlavor::Export) {
        let _ = writeln!(w.out, "    <SubTree ID=\"{}\"/>", esc(name));
    }
    w.out.push_str("  </TreeNodesModel>\n</root>\n");
    w.out
}
