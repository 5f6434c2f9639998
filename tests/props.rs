//! Property tests: random valid trees tick to completion under random leaf outcomes with the
//! engine's contract holding; random mutations of valid files never panic the loader.

use crate::common::*;
use arbor::bt::{Loader, NodeState, Status};
use proptest::prelude::*;

#[derive(Clone, Debug)]
enum G {
    Leaf(String),
    Composite(&'static str, Vec<G>),
    Parallel(i64, i64, Vec<G>),
    Branch(&'static str, Vec<G>),
    Decorator(&'static str, Option<String>, Box<G>),
}

fn leaf() -> impl Strategy<Value = G> {
    // A few Running ticks, then a result; the script repeats its last letter.
    ("R{0,3}", prop_oneof![Just("S"), Just("F")], "[SF]{0,3}")
        .prop_map(|(r, end, more)| G::Leaf(format!("{r}{end}{more}")))
}

/// A reactive node ticks its children from the first every tick, so a child before the last
/// that restarts its own wait each time (`delay`) keeps a later running child from ever
/// finishing, as in BehaviorTree.CPP, which refuses more than one asynchronous child in a
/// reactive sequence. Such trees do not finish by design, so only the last child keeps its
/// delays. (Scripts do not restart: a halted script goes on from where it was.)
fn reactive_safe(kind: &str, mut children: Vec<G>) -> Vec<G> {
    if kind.starts_with("reactive_") {
        let n = children.len();
        for c in children.iter_mut().take(n.saturating_sub(1)) {
            *c = without_delay(c.clone());
        }
    }
    children
}

/// `g` with every `delay` replaced by its child.
fn without_delay(g: G) -> G {
    match g {
        G::Decorator("delay", _, c) => without_delay(*c),
        G::Decorator(k, p, c) => G::Decorator(k, p, Box::new(without_delay(*c))),
        G::Composite(k, c) => G::Composite(k, c.into_iter().map(without_delay).collect()),
        G::Branch(k, c) => G::Branch(k, c.into_iter().map(without_delay).collect()),
        G::Parallel(s, f, c) => G::Parallel(s, f, c.into_iter().map(without_delay).collect()),
        leaf @ G::Leaf(_) => leaf,
    }
}

fn gen_tree() -> impl Strategy<Value = G> {
    leaf().prop_recursive(5, 60, 4, |inner| {
        prop_oneof![
            (
                prop_oneof![
                    Just("sequence"),
                    Just("reactive_sequence"),
                    Just("fallback"),
                    Just("reactive_fallback")
                ],
                prop::collection::vec(inner.clone(), 1..4)
            )
                .prop_map(|(k, c)| G::Composite(k, reactive_safe(k, c))),
            (
                prop::collection::vec(inner.clone(), 1..4),
                any::<u8>(),
                any::<u8>()
            )
                .prop_map(|(c, s, f)| {
                    let n = c.len() as i64;
                    G::Parallel(1 + s as i64 % n, 1 + f as i64 % n, c)
                }),
            (
                prop_oneof![Just("if_then_else"), Just("while_do_else")],
                prop::collection::vec(inner.clone(), 2..4)
            )
                .prop_map(|(k, c)| G::Branch(k, c)),
            (
                prop_oneof![
                    Just(("inverter", None)),
                    Just(("force_success", None)),
                    Just(("force_failure", None)),
                    Just(("run_once", None)),
                    (0i64..4).prop_map(|n| ("retry", Some(format!("n: {n}")))),
                    (0i64..4).prop_map(|n| ("repeat", Some(format!("n: {n}")))),
                    (1u32..6)
                        .prop_map(|t| ("timeout", Some(format!("seconds: {}", t as f64 * 0.1)))),
                    (0u32..3).prop_map(|t| ("delay", Some(format!("seconds: {}", t as f64 * 0.1)))),
                ],
                inner
            )
                .prop_map(|((k, p), c)| G::Decorator(k, p, Box::new(c))),
        ]
    })
}

fn render(g: &G, depth: usize, ids: &mut usize, out: &mut String) {
    let pad = "  ".repeat(depth);
    match g {
        G::Leaf(script) => {
            *ids += 1;
            out.push_str(&format!("{pad}script: {{id: l{ids}, results: {script}}}\n"));
        }
        G::Composite(k, c) | G::Branch(k, c) => {
            out.push_str(&format!("{pad}{k}:\n"));
            for x in c {
                out.push_str(&format!("{pad}  -\n"));
                render(x, depth + 2, ids, out);
            }
        }
        G::Parallel(s, f, c) => {
            out.push_str(&format!(
                "{pad}parallel:\n{pad}  success: {s}\n{pad}  failure: {f}\n{pad}  children:\n"
            ));
            for x in c {
                out.push_str(&format!("{pad}    -\n"));
                render(x, depth + 3, ids, out);
            }
        }
        G::Decorator(k, p, c) => {
            out.push_str(&format!("{pad}{k}:\n"));
            if let Some(p) = p {
                out.push_str(&format!("{pad}  {p}\n"));
            }
            out.push_str(&format!("{pad}  child:\n"));
            render(c, depth + 2, ids, out);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn random_trees_keep_the_contract_and_finish(g in gen_tree()) {
        let mut src = String::from("tree:\n");
        render(&g, 1, &mut 0, &mut src);
        let (_, mut t) = tree(&src);
        let mut ctx = TestCtx::default();
        let mut status = Status::Running;
        let mut ticks = 0;
        while status == Status::Running && ticks < 5_000 {
            status = t.tick(&mut ctx);
            ctx.t_s += 0.1;
            ticks += 1;
            prop_assert_eq!(t.state(0), status.into());
            if let Err(e) = check_contract(&ctx) { prop_assert!(false, "{}\n{}", e, src); }
        }
        prop_assert!(status != Status::Running, "did not finish in 5000 ticks:\n{}", src);
        for i in 1..t.len() {
            prop_assert_eq!(t.state(i), NodeState::Idle, "{} not idle after the root finished:\n{}", t.path(i), src);
        }
    }

    #[test]
    fn halting_mid_run_stops_every_leaf_once(g in gen_tree(), stop in 1usize..8) {
        let mut src = String::from("tree:\n");
        render(&g, 1, &mut 0, &mut src);
        let (_, mut t) = tree(&src);
        let mut ctx = TestCtx::default();
        for _ in 0..stop {
            if t.tick(&mut ctx) != Status::Running { break; }
            ctx.t_s += 0.1;
        }
        t.halt(&mut ctx);
        t.halt(&mut ctx);
        if let Err(e) = check_contract(&ctx) { prop_assert!(false, "{}\n{}", e, src); }
        for i in 0..t.len() {
            prop_assert_eq!(t.state(i), NodeState::Idle);
        }
    }

    #[test]
    fn mutated_files_never_panic_the_loader(
        which in 0usize..3,
        edits in prop::collection::vec((any::<prop::sample::Index>(), 0usize..12, "[ -~\n\t]{0,6}"), 1..6),
    ) {
        let sources = [
            std::fs::read_to_string("trees/demo.yaml").unwrap(),
            "version: 1\nblackboard: {x: 1.0}\ntree:\n  sequence:\n    - subtree: s\n      a: \"{x}\"\n    - retry:\n        n: 2\n        child:\n          wait: {seconds: 0.1}\nsubtrees:\n  s:\n    copy: {from: \"{a}\", to: \"{b}\"}\n".to_owned(),
            "version: 1\ntree:\n  parallel:\n    success: 1\n    children: [always_success, {timeout: {seconds: 1, child: {wait: {seconds: 2}}}}]\n".to_owned(),
        ];
        let mut src: Vec<char> = sources[which].chars().collect();
        for (at, del, ins) in edits {
            let i = at.index(src.len() + 1);
            let end = (i + del).min(src.len());
            src.splice(i..end, ins.chars());
        }
        let text: String = src.into_iter().collect();
        let r = registry();
        if let Ok(plan) = Loader::new(&r).plan_str("mutant.yaml", &text) {
            // Whatever loads must also build and tick.
            let mut t = plan.build(&r).unwrap();
            let mut ctx = TestCtx::default();
            for _ in 0..20 { t.tick(&mut ctx); ctx.t_s += 0.1; }
        }
    }
}
