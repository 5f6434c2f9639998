//! Test leaves and a test context: scripted actions whose results are given as a string, a
//! condition on a blackboard flag, and a log of every hook call to check the engine's contract.
#![allow(dead_code)]

use std::sync::Arc;

use arbor::bt::{
    Chooser, Context, Input, KindSpec, Leaf, LeafContext, LeafError, Loader, Plan, Registry,
    Status, Tree,
};

/// One hook call of a test leaf.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Call {
    Start(String),
    Running(String),
    Halted(String),
}

/// A clock advanced by hand and a log of leaf calls.
#[derive(Default, Debug)]
pub struct TestCtx {
    pub t_s: f64,
    pub log: Vec<Call>,
    /// What each call returned, parallel to `log` (None for halts).
    pub results: Vec<Option<Status>>,
    /// What the test's chooser answers a `choose_by` node (set between ticks).
    pub choice: Option<usize>,
    /// How many times a `choose_by` node has asked its chooser.
    pub asked: std::cell::Cell<usize>,
}

/// The test's chooser: the context's `choice`, counted.
struct Picker;

impl Chooser<TestCtx> for Picker {
    fn choose(&mut self, ctx: &TestCtx, _children: usize) -> Option<usize> {
        ctx.asked.set(ctx.asked.get() + 1);
        ctx.choice
    }
}

impl Context for TestCtx {
    fn now_s(&self) -> f64 {
        self.t_s
    }
}

impl TestCtx {
    /// Calls of leaf `id`, in order.
    pub fn calls(&self, id: &str) -> Vec<Call> {
        self.log
            .iter()
            .filter(|c| matches!(c, Call::Start(i) | Call::Running(i) | Call::Halted(i) if i == id))
            .cloned()
            .collect()
    }
    pub fn count(&self, call: Call) -> usize {
        self.log.iter().filter(|c| **c == call).count()
    }
    pub fn clear(&mut self) {
        self.log.clear();
        self.results.clear();
    }
}

pub fn start(id: &str) -> Call {
    Call::Start(id.into())
}
pub fn running(id: &str) -> Call {
    Call::Running(id.into())
}
pub fn halted(id: &str) -> Call {
    Call::Halted(id.into())
}

/// `script: {id: a, results: "RRS"}` returns R(unning), S(uccess), F(ailure) in turn on each
/// tick, across activations; the last letter repeats.
struct Scripted {
    id: String,
    script: Vec<Status>,
    next: usize,
}

impl Scripted {
    fn step(&mut self) -> Status {
        let s = self.script[self.next.min(self.script.len() - 1)];
        self.next += 1;
        s
    }
}

impl Leaf<TestCtx> for Scripted {
    fn on_start(&mut self, cx: &mut LeafContext<'_, TestCtx>) -> Status {
        let s = self.step();
        cx.ctx.log.push(Call::Start(self.id.clone()));
        cx.ctx.results.push(Some(s));
        s
    }
    fn on_running(&mut self, cx: &mut LeafContext<'_, TestCtx>) -> Status {
        let s = self.step();
        cx.ctx.log.push(Call::Running(self.id.clone()));
        cx.ctx.results.push(Some(s));
        s
    }
    fn on_halted(&mut self, cx: &mut LeafContext<'_, TestCtx>) {
        cx.ctx.log.push(Call::Halted(self.id.clone()));
        cx.ctx.results.push(None);
    }
}

/// `flag: {id: c, key: "{k}"}` succeeds while the bool at `key` is true.
struct Flag {
    id: String,
    key: Input<bool>,
}

impl Leaf<TestCtx> for Flag {
    fn on_running(&mut self, cx: &mut LeafContext<'_, TestCtx>) -> Status {
        let s = Status::from_bool(self.key.get(cx.bb).unwrap_or(false));
        cx.ctx.log.push(Call::Start(self.id.clone()));
        cx.ctx.results.push(Some(s));
        s
    }
}

/// `copy: {from: "{a}", to: "{b}"}` copies a float and succeeds: exercises output ports.
struct Copy {
    from: Input<f64>,
    to: arbor::bt::Output<f64>,
}

impl Leaf<TestCtx> for Copy {
    fn on_running(&mut self, cx: &mut LeafContext<'_, TestCtx>) -> Status {
        match self.from.get(cx.bb) {
            Ok(v) => {
                self.to.set(cx.bb, &arbor::bt::Value::Float(v));
                Status::Success
            }
            Err(_) => Status::Failure,
        }
    }
}

pub fn parse_script(s: &str) -> Result<Vec<Status>, String> {
    let v: Result<Vec<Status>, String> = s
        .chars()
        .map(|c| match c {
            'S' => Ok(Status::Success),
            'F' => Ok(Status::Failure),
            'R' => Ok(Status::Running),
            o => Err(format!("script letter `{o}` is not S, F or R")),
        })
        .collect();
    let v = v?;
    if v.is_empty() {
        return Err("script is empty".into());
    }
    Ok(v)
}

pub fn registry() -> Registry<TestCtx> {
    let mut r = Registry::new();
    r.register(
        KindSpec::action("script", "returns the statuses of `results` in turn")
            .input::<String>("id", "name in the call log")
            .input::<String>("results", "letters S, F, R"),
        Arc::new(|a| {
            let id = a.literal_str("id")?.unwrap_or_default();
            let results = a.literal_str("results")?.unwrap_or_default();
            Ok(Box::new(Scripted {
                id,
                script: parse_script(&results).map_err(|e| LeafError::port("results", e))?,
                next: 0,
            }))
        }),
    )
    .unwrap();
    r.register(
        KindSpec::condition("flag", "succeeds while a bool is true")
            .input::<String>("id", "name in the call log")
            .input::<bool>("key", "the bool"),
        Arc::new(|a| {
            let id = a.literal_str("id")?.unwrap_or_default();
            Ok(Box::new(Flag {
                id,
                key: a.input("key")?,
            }))
        }),
    )
    .unwrap();
    r.register(
        KindSpec::action("copy", "copies a float")
            .input::<f64>("from", "source")
            .output::<f64>("to", "destination"),
        Arc::new(|a| {
            Ok(Box::new(Copy {
                from: a.input("from")?,
                to: a.output("to")?,
            }))
        }),
    )
    .unwrap();
    r.register_chooser(
        KindSpec::chooser(
            "choose_by",
            "ChooseBy",
            "runs the child the context's `choice` names",
        ),
        Arc::new(|_| Ok(Box::new(Picker) as Box<dyn Chooser<TestCtx>>)),
    )
    .unwrap();
    r
}

/// Plans a tree from YAML text (with `version: 1` prepended) and builds it.
pub fn tree(src: &str) -> (Plan, Tree<TestCtx>) {
    let r = registry();
    let full = format!("version: 1\n{src}");
    let plan = Loader::new(&r)
        .plan_str("test.yaml", &full)
        .unwrap_or_else(|e| panic!("tree does not load:\n{e}\n---\n{full}"));
    let tree = plan.build(&r).unwrap_or_else(|e| panic!("{e}"));
    (plan, tree)
}

/// Checks the leaf contract on a call log: `on_running` and `on_halted` only while the leaf is
/// running (after a Running result, with no halt since), halts at most once per activation.
pub fn check_contract(ctx: &TestCtx) -> Result<(), String> {
    use std::collections::HashMap;
    let mut running: HashMap<&str, bool> = HashMap::new();
    for (i, (c, r)) in ctx.log.iter().zip(&ctx.results).enumerate() {
        match c {
            Call::Start(id) => {
                if running.get(id.as_str()).copied().unwrap_or(false) {
                    return Err(format!("call {i}: {id} started while running"));
                }
                running.insert(id, *r == Some(Status::Running));
            }
            Call::Running(id) => {
                if !running.get(id.as_str()).copied().unwrap_or(false) {
                    return Err(format!(
                        "call {i}: {id} ticked as running while not running (halted or finished)"
                    ));
                }
                running.insert(id, *r == Some(Status::Running));
            }
            Call::Halted(id) => {
                if !running.get(id.as_str()).copied().unwrap_or(false) {
                    return Err(format!("call {i}: {id} halted while not running"));
                }
                running.insert(id, false);
            }
        }
    }
    Ok(())
}
