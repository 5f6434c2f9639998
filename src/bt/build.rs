//! Building a [`Tree`] from a [`Plan`]: one arena node per plan node, leaves from the
//! registry's constructors.

use super::blackboard::{Blackboard, Source};
use super::error::{LoadError, LoadErrors};
use super::nodes::{
    Choose, Control, Delay, Fallback, IfThenElse, Parallel, Repeat, Retry, RunOnce, Sequence,
    Timeout,
};
use super::plan::{Plan, PlanNode};
use super::registry::{LeafArgs, NodeClass, Registry};
use super::tree::{Body, Node, Tree};
use super::value::Value;

fn lit_int(n: &PlanNode, name: &str) -> i64 {
    n.params
        .iter()
        .find(|p| p.name == name)
        .and_then(|p| match &p.source {
            Source::Literal(Value::Int(i)) => Some(*i),
            _ => None,
        })
        .unwrap_or(-1)
}

fn lit_float(n: &PlanNode, name: &str) -> f64 {
    n.params
        .iter()
        .find(|p| p.name == name)
        .and_then(|p| match &p.source {
            Source::Literal(Value::Float(x)) => Some(*x),
            Source::Literal(Value::Int(i)) => Some(*i as f64),
            _ => None,
        })
        .unwrap_or(0.0)
}

fn control(n: &PlanNode) -> Control {
    let kids = n.children.len();
    match n.kind.as_str() {
        "sequence" => Control::Sequence(Sequence::default()),
        "reactive_sequence" => Control::ReactiveSequence,
        "fallback" => Control::Fallback(Fallback::default()),
        "reactive_fallback" => Control::ReactiveFallback,
        "parallel" => Control::Parallel(Parallel::new(
            kids,
            Parallel::resolve(lit_int(n, "success"), kids) as usize,
            Parallel::resolve(lit_int(n, "failure"), kids) as usize,
        )),
        "if_then_else" => Control::IfThenElse(IfThenElse::default()),
        "while_do_else" => Control::WhileDoElse,
        "inverter" => Control::Inverter,
        "force_success" => Control::ForceSuccess,
        "force_failure" => Control::ForceFailure,
        "retry" => Control::Retry(Retry::new(lit_int(n, "n"))),
        "repeat" => Control::Repeat(Repeat::new(lit_int(n, "n"))),
        "run_once" => Control::RunOnce(RunOnce::default()),
        "keep_running_until_failure" => Control::KeepRunningUntilFailure,
        "timeout" => Control::Timeout(Timeout::new(lit_float(n, "seconds"))),
        "delay" => Control::Delay(Delay::new(lit_float(n, "seconds"))),
        other => unreachable!("control kind `{other}` has no rule"),
    }
}

impl Plan {
    /// Builds a fresh tree instance (one per episode: trees hold their leaves' state).
    pub fn build<C>(&self, registry: &Registry<C>) -> Result<Tree<C>, LoadErrors> {
        let mut nodes = Vec::with_capacity(self.nodes.len());
        let mut children = Vec::new();
        let mut errors = Vec::new();
        for n in &self.nodes {
            let ports: Vec<(String, Source)> = n
                .params
                .iter()
                .map(|p| (p.name.clone(), p.source.clone()))
                .collect();
            let args = LeafArgs {
                path: &n.path,
                file: n.location.path(),
                ports: &ports,
                children: n.children.len(),
            };
            let built = match n.class {
                NodeClass::SubTree => Ok(Body::Control(Control::SubTree)),
                NodeClass::Control if let Some(build) = registry.chooser(&n.kind) => {
                    match n.literal_str("rechoose").unwrap_or("end") {
                        "end" => build(&args).map(|c| Body::Choose(Choose::new(false), c)),
                        "tick" => build(&args).map(|c| Body::Choose(Choose::new(true), c)),
                        other => Err(super::kind::LeafError::Conflict(format!(
                            "`rechoose: {other}`: expected `end` (ask when the chosen child finishes) or `tick` (ask every tick)"
                        ))),
                    }
                }
                NodeClass::Control | NodeClass::Decorator => Ok(Body::Control(control(n))),
                NodeClass::Action | NodeClass::Condition => match registry.builder(&n.kind) {
                    Some(b) => b(&args).map(Body::Leaf),
                    None => Err(super::kind::LeafError::Unregistered(n.kind.clone())),
                },
            };
            let body = match built {
                Ok(body) => body,
                Err(e) => {
                    errors.push(LoadError {
                        location: n.location.clone(),
                        node_path: Some(n.path.clone()),
                        message: e.to_string(),
                    });
                    continue;
                }
            };
            nodes.push(Node {
                body,
                first: children.len() as u32,
                count: n.children.len() as u32,
                state: Default::default(),
                keeps_result: n.class == NodeClass::Action,
            });
            let id = nodes.len() as u32 - 1;
            children.extend(n.children.iter().map(|c| c - id - 1));
        }
        if !errors.is_empty() {
            return Err(LoadErrors(errors));
        }
        let bb = Blackboard::with_slots(
            self.slots.iter().map(|s| s.name.clone()).collect(),
            self.slots.iter().map(|s| s.init.clone()).collect(),
        );
        let timeouts = nodes
            .iter()
            .enumerate()
            .filter(|(_, n)| matches!(n.body, Body::Control(Control::Timeout(_))))
            .map(|(i, _)| i as u32)
            .collect();
        Ok(Tree {
            nodes,
            children,
            timeouts,
            paths: self.nodes.iter().map(|n| n.path.clone()).collect(),
            bb,
            observer: None,
            ticks: 0,
        })
    }
}
