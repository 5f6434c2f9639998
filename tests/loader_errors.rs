//! One test per class of load error: a bad file in `tests/bad/` and the exact message expected,
//! file, line and column included (lines and columns counted by hand in the files).

use crate::common;
use arbor::bt::Loader;

fn errors(name: &str) -> String {
    let r = common::registry();
    let path = format!("tests/bad/{name}");
    match Loader::new(&r).load(std::path::Path::new(&path)) {
        Ok(_) => panic!("{path} loaded without error"),
        Err(e) => e.to_string(),
    }
}

macro_rules! case {
    ($name:ident, $file:literal, $want:expr) => {
        #[test]
        fn $name() {
            assert_eq!(errors($file), $want);
        }
    };
}

case!(
    unknown_node_kind_suggests_the_closest,
    "unknown_kind.yaml",
    "tests/bad/unknown_kind.yaml:5:7: tree/sequence[1]/sequnce: unknown node kind `sequnce`; did you mean `sequence`?"
);
case!(
    missing_parameter_names_its_type_and_meaning,
    "missing_param.yaml",
    "tests/bad/missing_param.yaml:4:7: tree/sequence[0]/wait: missing parameter `seconds` of `wait` (float: how long to wait, seconds of context time)"
);
case!(
    unknown_parameter_suggests_the_declared_one,
    "unknown_param.yaml",
    "tests/bad/unknown_param.yaml:4:5: tree/wait: unknown parameter `secnds` of `wait`; did you mean `seconds`? (expected one of: seconds)"
);
case!(
    mistyped_parameter_points_at_the_value,
    "mistyped_param.yaml",
    "tests/bad/mistyped_param.yaml:5:18: tree/sequence[0]/wait: parameter `seconds` of `wait` expects a float; found a string `soon`"
);
case!(
    wrong_number_of_children,
    "wrong_children.yaml",
    "tests/bad/wrong_children.yaml:3:3: tree/if_then_else: `if_then_else` takes 2 or 3 children; found 1"
);
case!(
    undefined_subtree_suggests_a_defined_one,
    "undefined_subtree.yaml",
    "tests/bad/undefined_subtree.yaml:5:16: tree/sequence[1]/pik: undefined subtree `pik`; did you mean `pick`?"
);
case!(
    subtree_recursion_names_the_cycle,
    "recursion.yaml",
    "tests/bad/recursion.yaml:11:18: subtrees/b: subtree recursion: a -> b -> a"
);
case!(
    duplicate_subtree_across_an_include,
    "duplicate_subtree.yaml",
    "tests/bad/dup_lib.yaml:3:3: duplicate subtree `pick`; first defined at tests/bad/duplicate_subtree.yaml:6:3"
);
case!(
    a_subtree_port_it_never_uses_is_refused_at_its_default,
    "unused_port.yaml",
    "tests/bad/unused_port.yaml:6:36: tree/waiter: subtree `waiter` declares port `sconds`, which it never uses"
);
case!(
    ports_without_tree_says_where_the_node_goes,
    "ports_without_tree.yaml",
    "tests/bad/ports_without_tree.yaml:6:5: subtree `waiter` gives `ports:`; its node then goes under `tree:` (`waiter: { ports: {...}, tree: <node> }`)"
);
case!(
    a_call_of_the_wrong_type_for_a_ports_default_names_both,
    "port_default_type.yaml",
    "tests/bad/port_default_type.yaml:9:24: tree/waiter/wait: parameter `seconds` of `wait` expects a float, but blackboard key `{seconds}` holds a string (set at tests/bad/port_default_type.yaml:4:12)"
);
case!(
    duplicate_key_in_a_map,
    "duplicate_key.yaml",
    "tests/bad/duplicate_key.yaml:5:5: duplicate key `seconds` in this mapping"
);
case!(
    missing_included_file_points_at_the_include,
    "missing_include.yaml",
    "tests/bad/missing_include.yaml:3:5: cannot read included file `tests/bad/no_such_file.yaml`: No such file or directory (os error 2)"
);
case!(
    include_cycle,
    "cycle_a.yaml",
    "tests/bad/cycle_b.yaml:2:11: include cycle: tests/bad/cycle_a.yaml -> tests/bad/cycle_b.yaml -> tests/bad/cycle_a.yaml"
);
case!(
    reference_nothing_provides,
    "unprovided_key.yaml",
    "tests/bad/unprovided_key.yaml:4:23: tree/sequence[0]/wait: parameter `seconds` of `wait` reads blackboard key `{delay_s}`, which nothing provides (not in `blackboard:`, not remapped by a subtree call, not written by any output port)"
);
case!(
    yaml_syntax_error,
    "syntax_error.yaml",
    "tests/bad/syntax_error.yaml:5:4: YAML syntax error: while parsing a block mapping, did not find expected key"
);
case!(
    empty_file,
    "empty.yaml",
    "tests/bad/empty.yaml:1:1: the file is empty; expected a tree file (version, tree, ...)"
);
case!(
    unsupported_version,
    "bad_version.yaml",
    "tests/bad/bad_version.yaml:1:10: unsupported format version 2; this arbor reads version 1"
);
case!(
    unknown_top_level_key,
    "unknown_top_key.yaml",
    "tests/bad/unknown_top_key.yaml:2:1: unknown top-level key `tre`; did you mean `tree`? (expected one of: version, task, rate_hz, world, blackboard, include, tree, subtrees)"
);
case!(
    blackboard_type_mismatch_names_both_places,
    "key_type_mismatch.yaml",
    "tests/bad/key_type_mismatch.yaml:5:19: tree/wait: parameter `seconds` of `wait` expects a float, but blackboard key `{delay_s}` holds a string (set at tests/bad/key_type_mismatch.yaml:3:12)"
);
case!(
    remap_of_a_port_the_subtree_does_not_use,
    "unused_remap.yaml",
    "tests/bad/unused_remap.yaml:4:11: tree/pause: subtree `pause` has no port `secnds`; did you mean `seconds`? (it uses: seconds)\ntests/bad/unused_remap.yaml:7:21: tree/pause/wait: parameter `seconds` of `wait` reads blackboard key `{seconds}`, which nothing provides (not in `blackboard:`, not remapped by a subtree call, not written by any output port)"
);
case!(
    structural_parameter_takes_no_reference,
    "literal_only.yaml",
    "tests/bad/literal_only.yaml:4:8: tree/retry: parameter `n` of `retry` takes a literal int, not the reference `{attempts}`"
);
case!(
    unquoted_reference_gets_a_hint,
    "unquoted_ref.yaml",
    "tests/bad/unquoted_ref.yaml:4:23: tree/sequence[0]/wait: parameter `seconds` of `wait` expects a float; found a map; an unquoted {key} is a YAML map, quote it: \"{delay_s}\""
);
case!(
    parallel_threshold_beyond_its_children,
    "parallel_threshold.yaml",
    "tests/bad/parallel_threshold.yaml:3:3: tree/parallel: parallel `success: 3` needs between 1 and 2 children to decide (it has 2); use -1 for all"
);
case!(
    decorator_shorthand_without_its_parameter,
    "decorator_missing_param.yaml",
    "tests/bad/decorator_missing_param.yaml:3:3: tree/retry: `retry` needs parameter `n`: write `retry: {n: ..., child: ...}`"
);
case!(
    every_error_of_a_file_is_reported,
    "several_errors.yaml",
    "tests/bad/several_errors.yaml:5:13: tree/sequence[1]/wait: `wait` is a leaf and takes a map of parameters; found a list\ntests/bad/several_errors.yaml:6:7: tree/sequence[2]/delay: `delay` `seconds: -1` must be a finite number of 0 or more\ntests/bad/several_errors.yaml:9:7: tree/sequence[3]/inverter: `inverter` needs exactly 1 child; found none"
);

#[test]
fn a_tree_file_that_does_not_exist() {
    assert_eq!(
        errors("no_such_tree.yaml"),
        "tests/bad/no_such_tree.yaml: cannot read tree file: No such file or directory (os error 2)"
    );
}

#[test]
fn errors_carry_structured_locations() {
    let r = common::registry();
    let e = Loader::new(&r)
        .plan(std::path::Path::new("tests/bad/unknown_kind.yaml"))
        .unwrap_err();
    let e = &e.0[0];
    assert_eq!((e.location.line, e.location.col), (5, 7));
    assert_eq!(e.node_path.as_deref(), Some("tree/sequence[1]/sequnce"));
}

case!(
    a_choice_asked_neither_at_the_end_nor_every_tick,
    "choose_rechoose.yaml",
    "tests/bad/choose_rechoose.yaml:3:3: tree/choose_by: `choose_by` `rechoose: sometimes` must be `end` (ask when the chosen child finishes) or `tick` (ask every tick)"
);
case!(
    a_choice_of_one_child,
    "choose_one_child.yaml",
    "tests/bad/choose_one_child.yaml:3:3: tree/choose_by: `choose_by` takes at least 2 children; found 1"
);
