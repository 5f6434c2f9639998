//! Semantics of every built-in node, with scripted leaves and a stepped clock.

use crate::common::*;
use arbor::bt::{NodeState, Status, Value};

fn run(src: &str, ticks: usize) -> (Vec<Status>, TestCtx) {
    let (_, mut t) = tree(src);
    let mut ctx = TestCtx::default();
    let mut out = Vec::new();
    for _ in 0..ticks {
        out.push(t.tick(&mut ctx));
        ctx.t_s += 0.1;
    }
    check_contract(&ctx).unwrap();
    (out, ctx)
}

use Status::{Failure as F, Running as R, Success as S};

#[test]
fn sequence_resumes_the_running_child_without_reticking_earlier_ones() {
    let (st, ctx) = run(
        "tree:\n  sequence:\n    - script: {id: a, results: S}\n    - script: {id: b, results: RRS}\n    - script: {id: c, results: S}\n",
        3,
    );
    assert_eq!(st, [R, R, S]);
    assert_eq!(ctx.calls("a"), [start("a")]);
    assert_eq!(ctx.calls("b"), [start("b"), running("b"), running("b")]);
    assert_eq!(ctx.calls("c"), [start("c")]);
}

#[test]
fn sequence_fails_at_first_failure_and_restarts_from_the_first_child() {
    let (st, ctx) = run(
        "tree:\n  sequence:\n    - script: {id: a, results: S}\n    - script: {id: b, results: FS}\n    - script: {id: c, results: S}\n",
        2,
    );
    assert_eq!(st, [F, S]);
    assert_eq!(ctx.calls("a").len(), 2);
    assert_eq!(ctx.calls("c").len(), 1);
}

#[test]
fn fallback_tries_children_in_order_and_resumes_the_running_one() {
    let (st, ctx) = run(
        "tree:\n  fallback:\n    - script: {id: a, results: F}\n    - script: {id: b, results: RS}\n    - script: {id: c, results: S}\n",
        2,
    );
    assert_eq!(st, [R, S]);
    assert_eq!(ctx.calls("a").len(), 1);
    assert!(ctx.calls("c").is_empty());
    let (st, _) = run(
        "tree:\n  fallback:\n    - always_failure\n    - always_failure\n",
        1,
    );
    assert_eq!(st, [F]);
}

#[test]
fn reactive_sequence_halts_the_running_child_exactly_once_when_an_earlier_condition_fails() {
    // The condition is re-checked every tick; when it turns false the running action is halted
    // once, by the reactive sequence, and not again by the fallback above it.
    let src = "blackboard: {ok: true}\ntree:\n  fallback:\n    - reactive_sequence:\n        - flag: {id: c, key: \"{ok}\"}\n        - script: {id: act, results: R}\n    - script: {id: other, results: R}\n";
    let (_, mut t) = tree(src);
    let mut ctx = TestCtx::default();
    assert_eq!(t.tick(&mut ctx), R);
    assert_eq!(t.tick(&mut ctx), R);
    let ok = t.blackboard().slot("ok").unwrap();
    t.blackboard_mut().set(ok, &Value::Bool(false));
    assert_eq!(t.tick(&mut ctx), R); // fallback moves on to `other`
    assert_eq!(ctx.count(halted("act")), 1);
    assert_eq!(
        ctx.calls("c").len(),
        3,
        "the condition is ticked every tick"
    );
    assert_eq!(
        ctx.calls("act"),
        [start("act"), running("act"), halted("act")]
    );
    t.halt(&mut ctx);
    assert_eq!(ctx.count(halted("act")), 1);
    assert_eq!(ctx.count(halted("other")), 1);
    check_contract(&ctx).unwrap();
}

#[test]
fn reactive_sequence_halts_a_later_running_child_when_an_earlier_one_starts_running() {
    let src = "blackboard: {ok: false}\ntree:\n  reactive_sequence:\n    - reactive_fallback:\n        - flag: {id: c, key: \"{ok}\"}\n        - script: {id: first, results: R}\n    - script: {id: second, results: R}\n";
    let (_, mut t) = tree(src);
    let mut ctx = TestCtx::default();
    let ok = t.blackboard().slot("ok").unwrap();
    assert_eq!(t.tick(&mut ctx), R); // `first` runs
    t.blackboard_mut().set(ok, &Value::Bool(true));
    assert_eq!(t.tick(&mut ctx), R); // the condition pre-empts `first`; `second` runs
    assert_eq!(ctx.count(halted("first")), 1);
    t.blackboard_mut().set(ok, &Value::Bool(false));
    assert_eq!(t.tick(&mut ctx), R); // `first` runs again: `second` is halted
    assert_eq!(ctx.count(halted("second")), 1);
    assert_eq!(
        ctx.calls("first"),
        [start("first"), halted("first"), start("first")]
    );
    check_contract(&ctx).unwrap();
}

#[test]
fn reactive_fallback_preempts_the_running_child_when_a_higher_priority_one_succeeds() {
    let src = "blackboard: {done: false}\ntree:\n  reactive_fallback:\n    - flag: {id: c, key: \"{done}\"}\n    - script: {id: work, results: R}\n";
    let (_, mut t) = tree(src);
    let mut ctx = TestCtx::default();
    assert_eq!(t.tick(&mut ctx), R);
    assert_eq!(t.tick(&mut ctx), R);
    let s = t.blackboard().slot("done").unwrap();
    t.blackboard_mut().set(s, &Value::Bool(true));
    assert_eq!(t.tick(&mut ctx), S);
    assert_eq!(
        ctx.calls("work"),
        [start("work"), running("work"), halted("work")]
    );
    check_contract(&ctx).unwrap();
}

#[test]
fn parallel_decides_on_thresholds_and_halts_its_running_children() {
    let src = "tree:\n  parallel:\n    success: 2\n    children:\n      - script: {id: a, results: RS}\n      - script: {id: b, results: S}\n      - script: {id: c, results: R}\n";
    let (st, ctx) = run(src, 2);
    assert_eq!(st, [R, S]);
    assert_eq!(
        ctx.calls("b"),
        [start("b")],
        "a finished child is not ticked again"
    );
    assert_eq!(
        ctx.calls("c"),
        [start("c"), halted("c")],
        "decided as soon as the threshold is met"
    );

    // One failure (the default threshold) fails it and halts the rest.
    let src = "tree:\n  parallel:\n    children:\n      - script: {id: a, results: R}\n      - script: {id: b, results: RF}\n";
    let (st, ctx) = run(src, 2);
    assert_eq!(st, [R, F]);
    assert_eq!(ctx.count(halted("a")), 1);

    // Failure once success is out of reach: success 2 of 2, one fails.
    let src = "tree:\n  parallel:\n    success: -1\n    failure: -1\n    children:\n      - script: {id: a, results: R}\n      - script: {id: b, results: F}\n";
    let (st, ctx) = run(src, 1);
    assert_eq!(st, [F]);
    assert_eq!(ctx.count(halted("a")), 1);
}

#[test]
fn if_then_else_checks_the_condition_once_per_activation() {
    let src = "blackboard: {c: true}\ntree:\n  if_then_else:\n    - flag: {id: c, key: \"{c}\"}\n    - script: {id: then, results: RRS}\n    - script: {id: else, results: S}\n";
    let (st, ctx) = run(src, 4);
    assert_eq!(st, [R, R, S, S]);
    assert_eq!(ctx.calls("c").len(), 2);
    assert_eq!(ctx.calls("else").len(), 0);
    let (st, _) = run(
        "blackboard: {c: false}\ntree:\n  if_then_else:\n    - flag: {id: c, key: \"{c}\"}\n    - always_success\n",
        1,
    );
    assert_eq!(st, [F]);
}

#[test]
fn while_do_else_switches_branches_and_halts_the_one_not_taken() {
    let src = "blackboard: {c: true}\ntree:\n  while_do_else:\n    - flag: {id: c, key: \"{c}\"}\n    - script: {id: do, results: R}\n    - script: {id: else, results: R}\n";
    let (_, mut t) = tree(src);
    let mut ctx = TestCtx::default();
    assert_eq!(t.tick(&mut ctx), R);
    let c = t.blackboard().slot("c").unwrap();
    t.blackboard_mut().set(c, &Value::Bool(false));
    assert_eq!(t.tick(&mut ctx), R);
    assert_eq!(ctx.calls("do"), [start("do"), halted("do")]);
    t.blackboard_mut().set(c, &Value::Bool(true));
    assert_eq!(t.tick(&mut ctx), R);
    assert_eq!(ctx.calls("else"), [start("else"), halted("else")]);
    check_contract(&ctx).unwrap();
}

#[test]
fn inverter_and_force_decorators() {
    for (node, child, want) in [
        ("inverter", "always_success", F),
        ("inverter", "always_failure", S),
        ("force_success", "always_failure", S),
        ("force_failure", "always_success", F),
    ] {
        let (st, _) = run(&format!("tree:\n  {node}: {child}\n"), 1);
        assert_eq!(st, [want], "{node} of {child}");
    }
    let (st, _) = run("tree:\n  inverter:\n    script: {id: a, results: RF}\n", 2);
    assert_eq!(st, [R, S]);
}

#[test]
fn retry_makes_exactly_n_attempts() {
    // A child that fails in the tick it started: one attempt a tick (BT.CPP's rule, checked
    // against BT.CPP itself in tests/btcpp.rs).
    let (st, ctx) = run(
        "tree:\n  retry:\n    n: 3\n    child:\n      script: {id: a, results: F}\n",
        3,
    );
    assert_eq!(st, [R, R, F]);
    assert_eq!(ctx.count(start("a")), 3);
    let (st, ctx) = run(
        "tree:\n  retry:\n    n: 5\n    child:\n      script: {id: a, results: FFS}\n",
        3,
    );
    assert_eq!(st, [R, R, S]);
    assert_eq!(ctx.count(start("a")), 3);
    // A child that fails after running is restarted within the same tick.
    let (st, ctx) = run(
        "tree:\n  retry:\n    n: 2\n    child:\n      script: {id: a, results: RFRS}\n",
        3,
    );
    assert_eq!(st, [R, R, S]);
    assert_eq!(
        ctx.calls("a"),
        [start("a"), running("a"), start("a"), running("a")]
    );
    // Forever: yields between instant failures so every tick ends.
    let (st, ctx) = run(
        "tree:\n  retry:\n    n: -1\n    child:\n      script: {id: a, results: FFFFS}\n",
        5,
    );
    assert_eq!(st, [R, R, R, R, S]);
    assert_eq!(ctx.count(start("a")), 5);
}

#[test]
fn repeat_needs_n_successes_and_stops_at_the_first_failure() {
    // A child that succeeds in the tick it started: one cycle a tick, as in BT.CPP.
    let (st, ctx) = run(
        "tree:\n  repeat:\n    n: 4\n    child:\n      script: {id: a, results: S}\n",
        4,
    );
    assert_eq!(st, [R, R, R, S]);
    assert_eq!(ctx.count(start("a")), 4);
    let (st, ctx) = run(
        "tree:\n  repeat:\n    n: 4\n    child:\n      script: {id: a, results: SSF}\n",
        3,
    );
    assert_eq!(st, [R, R, F]);
    assert_eq!(ctx.count(start("a")), 3);
    let (st, ctx) = run(
        "tree:\n  repeat:\n    n: -1\n    child:\n      script: {id: a, results: SSF}\n",
        3,
    );
    assert_eq!(st, [R, R, F]);
    assert_eq!(ctx.count(start("a")), 3);
}

#[test]
fn run_once_ticks_its_child_to_completion_once_then_repeats_the_result() {
    let (st, ctx) = run("tree:\n  run_once:\n    script: {id: a, results: RFS}\n", 4);
    assert_eq!(st, [R, F, F, F]);
    assert_eq!(ctx.calls("a").len(), 2);
}

#[test]
fn keep_running_until_failure_restarts_a_succeeding_child() {
    let (st, ctx) = run(
        "tree:\n  keep_running_until_failure:\n    script: {id: a, results: SSRF}\n",
        4,
    );
    assert_eq!(st, [R, R, R, F]);
    assert_eq!(
        ctx.calls("a"),
        [start("a"), start("a"), start("a"), running("a")]
    );
}

#[test]
fn timeout_halts_and_fails_at_the_deadline_of_the_context_clock() {
    // Clock steps 0.1 s a tick: ticked at t = 0.0 … 0.4, failing at t = 0.5.
    let (st, ctx) = run(
        "tree:\n  timeout:\n    seconds: 0.45\n    child:\n      script: {id: a, results: R}\n",
        6,
    );
    assert_eq!(st, [R, R, R, R, R, F]);
    assert_eq!(ctx.count(halted("a")), 1);
    assert_eq!(ctx.calls("a").len(), 6);
    // A child finishing in time passes its status through; the timer restarts next activation.
    let (st, _) = run(
        "tree:\n  timeout:\n    seconds: 0.25\n    child:\n      script: {id: a, results: RSRRRR}\n",
        6,
    );
    assert_eq!(st, [R, S, R, R, R, F]);
}

#[test]
fn delay_waits_on_the_context_clock_before_ticking_the_child() {
    let (st, ctx) = run(
        "tree:\n  delay:\n    seconds: 0.25\n    child:\n      script: {id: a, results: S}\n",
        4,
    );
    assert_eq!(st, [R, R, R, S]);
    assert_eq!(ctx.calls("a").len(), 1);
}

#[test]
fn wait_uses_the_context_clock() {
    let (st, _) = run("tree:\n  wait: {seconds: 0.3}\n", 5);
    assert_eq!(st, [R, R, R, S, R]);
}

#[test]
fn nothing_is_ticked_after_being_halted_until_it_restarts() {
    let src = "tree:\n  sequence:\n    - script: {id: a, results: R}\n";
    let (_, mut t) = tree(src);
    let mut ctx = TestCtx::default();
    t.tick(&mut ctx);
    t.tick(&mut ctx);
    t.halt(&mut ctx);
    t.halt(&mut ctx);
    assert_eq!(ctx.calls("a"), [start("a"), running("a"), halted("a")]);
    assert!((0..t.len()).all(|i| t.state(i) == NodeState::Idle));
    t.tick(&mut ctx);
    assert_eq!(
        ctx.calls("a").last(),
        Some(&start("a")),
        "a halted leaf restarts with on_start"
    );
    check_contract(&ctx).unwrap();
}

#[test]
fn finished_composites_leave_every_child_idle() {
    let (_, mut t) = tree(
        "tree:\n  sequence:\n    - always_success\n    - fallback:\n        - always_failure\n        - always_success\n",
    );
    let mut ctx = TestCtx::default();
    assert_eq!(t.tick(&mut ctx), S);
    for i in 1..t.len() {
        assert_eq!(t.state(i), NodeState::Idle, "{}", t.path(i));
    }
    assert_eq!(t.state(0), NodeState::Success);
}

#[test]
fn subtree_remapping_connects_scopes_and_keeps_the_rest_private() {
    let src = "blackboard: {x: 1.5}\ntree:\n  sequence:\n    - subtree: mover\n      src: \"{x}\"\n      dst: \"{y}\"\n    - copy: {from: \"{y}\", to: \"{z}\"}\nsubtrees:\n  mover:\n    sequence:\n      - copy: {from: \"{src}\", to: \"{tmp}\"}\n      - copy: {from: \"{tmp}\", to: \"{dst}\"}\n";
    let (_, mut t) = tree(src);
    let mut ctx = TestCtx::default();
    assert_eq!(t.tick(&mut ctx), S);
    let bb = t.blackboard();
    assert_eq!(bb.get::<f64>(bb.slot("z").unwrap()).unwrap(), 1.5);
    assert!(
        bb.slot("tmp").is_none(),
        "`tmp` is private to the subtree scope"
    );
    assert!(bb.slot("tree/sequence[0]/mover:tmp").is_some());
}

#[test]
fn autoremap_shares_unmapped_keys_with_the_caller() {
    let src = "blackboard: {x: 2.0}\ntree:\n  sequence:\n    - subtree: s\n      _autoremap: true\n    - copy: {from: \"{y}\", to: \"{z}\"}\nsubtrees:\n  s:\n    copy: {from: \"{x}\", to: \"{y}\"}\n";
    let (_, mut t) = tree(src);
    let mut ctx = TestCtx::default();
    assert_eq!(t.tick(&mut ctx), S);
    let bb = t.blackboard();
    assert_eq!(bb.get::<f64>(bb.slot("z").unwrap()).unwrap(), 2.0);
}

#[test]
fn literal_remaps_initialise_the_subtree_scope() {
    let src =
        "tree:\n  subtree: s\n  v: 3\nsubtrees:\n  s:\n    copy: {from: \"{v}\", to: \"{out}\"}\n";
    let (_, mut t) = tree(src);
    let mut ctx = TestCtx::default();
    assert_eq!(t.tick(&mut ctx), S);
    let bb = t.blackboard();
    assert_eq!(bb.get::<f64>(bb.slot("tree/s:out").unwrap()).unwrap(), 3.0);
}

#[test]
fn included_files_provide_subtrees() {
    let dir = std::env::temp_dir().join(format!("arbor-include-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("lib.yaml"),
        "version: 1\nsubtrees:\n  twice:\n    repeat:\n      n: 2\n      child: always_success\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("main.yaml"),
        "version: 1\ninclude: [lib.yaml]\ntree:\n  subtree: twice\n",
    )
    .unwrap();
    let r = registry();
    let (_, mut t) = arbor::bt::Loader::new(&r)
        .load(&dir.join("main.yaml"))
        .unwrap();
    let mut ctx = TestCtx::default();
    assert_eq!(t.tick(&mut ctx), R, "the first of two cycles");
    assert_eq!(t.tick(&mut ctx), S);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn choose_asked_every_tick_halts_the_child_it_leaves_exactly_once() {
    let (_, mut t) = tree(
        "tree:\n  choose_by:\n    rechoose: tick\n    children:\n      - script: {id: a, results: R}\n      - script: {id: b, results: R}\n",
    );
    let mut ctx = TestCtx::default();
    for choice in [0, 0, 1, 1, 0] {
        ctx.choice = Some(choice);
        assert_eq!(t.tick(&mut ctx), R);
    }
    assert_eq!(ctx.asked.get(), 5, "asked at every tick");
    assert_eq!(
        ctx.calls("a"),
        [start("a"), running("a"), halted("a"), start("a")],
        "left once, halted once, started afresh when chosen again"
    );
    assert_eq!(ctx.calls("b"), [start("b"), running("b"), halted("b")]);
    check_contract(&ctx).unwrap();
}

#[test]
fn choose_asked_at_the_end_keeps_its_child_until_it_finishes() {
    let (_, mut t) = tree(
        "tree:\n  keep_running_until_failure:\n    choose_by:\n      children:\n        - script: {id: a, results: RRS}\n        - script: {id: b, results: S}\n",
    );
    let mut ctx = TestCtx::default();
    ctx.choice = Some(0);
    assert_eq!(t.tick(&mut ctx), R);
    // A new answer is not asked for while `a` runs.
    ctx.choice = Some(1);
    assert_eq!(t.tick(&mut ctx), R);
    assert_eq!(t.tick(&mut ctx), R); // `a` succeeds, the node with it; the loop goes on
    assert_eq!(ctx.asked.get(), 1);
    assert_eq!(t.tick(&mut ctx), R); // a new activation asks again and runs `b`
    assert_eq!(ctx.asked.get(), 2);
    assert_eq!(ctx.calls("a"), [start("a"), running("a"), running("a")]);
    assert_eq!(ctx.calls("b"), [start("b")]);
    assert_eq!(
        ctx.count(halted("a")),
        0,
        "a child that finished is not halted"
    );
    check_contract(&ctx).unwrap();
}

#[test]
fn choose_fails_when_its_chooser_names_no_child() {
    let src = "tree:\n  choose_by:\n    children:\n      - script: {id: a, results: R}\n      - script: {id: b, results: R}\n";
    for choice in [None, Some(2)] {
        let (_, mut t) = tree(src);
        let mut ctx = TestCtx::default();
        ctx.choice = choice;
        assert_eq!(t.tick(&mut ctx), F, "{choice:?}");
        assert!(ctx.log.is_empty(), "no child runs");
    }
}

#[test]
fn choose_halted_from_above_halts_its_running_child_once() {
    let (_, mut t) = tree(
        "blackboard: {ok: true}\ntree:\n  reactive_sequence:\n    - flag: {id: c, key: \"{ok}\"}\n    - choose_by:\n        rechoose: tick\n        children:\n          - script: {id: a, results: R}\n          - script: {id: b, results: R}\n",
    );
    let mut ctx = TestCtx::default();
    ctx.choice = Some(1);
    assert_eq!(t.tick(&mut ctx), R);
    let ok = t.blackboard().slot("ok").unwrap();
    t.blackboard_mut().set(ok, &Value::Bool(false));
    assert_eq!(t.tick(&mut ctx), F);
    assert_eq!(ctx.calls("b"), [start("b"), halted("b")]);
    // Chosen afresh after the halt: the node kept no choice.
    t.blackboard_mut().set(ok, &Value::Bool(true));
    ctx.choice = Some(0);
    assert_eq!(t.tick(&mut ctx), R);
    assert_eq!(ctx.calls("a"), [start("a")]);
    check_contract(&ctx).unwrap();
}
