//! No input makes the loader panic, hang or eat memory: empty files, random bytes, very deep
//! nesting, alias bombs, huge files, and exponential subtree expansion.

use crate::common;
use arbor::bt::Loader;

fn load(src: &str) -> String {
    let r = common::registry();
    match Loader::new(&r).plan_str("input.yaml", src) {
        Ok(_) => "ok".into(),
        Err(e) => e.to_string(),
    }
}

#[test]
fn twenty_thousand_levels_of_flow_nesting_are_refused() {
    // saphyr's scanner stops flow collections at 256 levels, before our own depth guard.
    let src = format!(
        "version: 1\ntree: {}{}\n",
        "[".repeat(20_000),
        "]".repeat(20_000)
    );
    let e = load(&src);
    assert!(
        e.starts_with("input.yaml:2:") && e.contains("recursion limit exceeded"),
        "{e}"
    );
    let src = format!("version: 1\ntree: {}{}\n", "[".repeat(200), "]".repeat(200));
    assert_eq!(
        load(&src),
        "input.yaml:2:106: nesting deeper than 100 levels"
    );
}

#[test]
fn two_thousand_levels_of_block_nesting_are_refused() {
    // Block style needs one more column a level: 2,000 levels is 2 MB of indentation.
    let mut src = String::from("version: 1\ntree:\n");
    for i in 0..2_000 {
        src.push_str(&" ".repeat(i + 1));
        src.push_str("inverter:\n");
    }
    let e = load(&src);
    assert!(e.contains("nesting deeper than 100 levels"), "{e}");
}

#[test]
fn deep_but_legal_decorator_chains_load() {
    // 40 nested decorators stay inside the YAML depth limit and build a 41-node tree.
    let mut src = String::from("version: 1\ntree:\n");
    for i in 0..40 {
        src.push_str(&" ".repeat(2 * i + 2));
        src.push_str("inverter:\n");
    }
    src.push_str(&" ".repeat(82));
    src.push_str("always_success\n");
    assert_eq!(load(&src), "ok");
}

#[test]
fn billion_laughs_alias_bomb_is_refused() {
    let mut src = String::from("version: 1\na0: &a0 [x, x, x, x, x, x, x, x, x, x]\n");
    for i in 1..10 {
        let refs = vec![format!("*a{}", i - 1); 10].join(", ");
        src.push_str(&format!("a{i}: &a{i} [{refs}]\n"));
    }
    src.push_str("tree: always_success\n");
    let e = load(&src);
    assert!(
        e.contains("document expands to more than 100000 YAML nodes"),
        "{e}"
    );
}

#[test]
fn huge_file_is_refused_before_parsing() {
    let src = format!(
        "version: 1\ntree: always_success\n#{}\n",
        "x".repeat(5 << 20)
    );
    let e = load(&src);
    assert!(e.contains("tree files are limited to 4194304 bytes"), "{e}");
}

#[test]
fn exponential_subtree_expansion_is_refused() {
    // Each level calls the next ten times: 10^6 leaves if expanded.
    let mut src = String::from("version: 1\ntree:\n  subtree: l0\nsubtrees:\n");
    for i in 0..6 {
        src.push_str(&format!("  l{i}:\n    sequence:\n"));
        for _ in 0..10 {
            src.push_str(&format!("      - subtree: l{}\n", i + 1));
        }
    }
    src.push_str("  l6:\n    always_success\n");
    let e = load(&src);
    assert!(
        e.contains("the tree expands to more than 100000 nodes"),
        "{e}"
    );
}

#[test]
fn random_bytes_and_odd_documents_give_errors_not_panics() {
    let mut seed = 0x9e3779b97f4a7c15u64;
    for len in [0usize, 1, 7, 64, 1000] {
        for _ in 0..50 {
            let bytes: Vec<u8> = (0..len)
                .map(|_| {
                    seed ^= seed << 13;
                    seed ^= seed >> 7;
                    seed ^= seed << 17;
                    (seed >> 24) as u8
                })
                .collect();
            let src = String::from_utf8_lossy(&bytes);
            let _ = load(&src);
        }
    }
    for src in [
        "",
        "---",
        "~",
        "[]",
        "42",
        "version: 1\n---\nversion: 1\n",
        "version: 1\ntree: !!binary aGk=\n",
        "version: 1\n? [a]\n: b\n",
        "version: 1\ntree:\n  1: 2\n",
        "\u{feff}version: 1\ntree: always_success\n",
        "version: 1\ntree: &x [*x]\n",
    ] {
        let _ = load(src);
    }
}

#[test]
fn non_utf8_file_is_a_clear_error() {
    let dir = std::env::temp_dir().join(format!("arbor-bytes-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("bin.yaml");
    std::fs::write(&f, [b'v', b':', 0xff, 0xfe, b'\n']).unwrap();
    let r = common::registry();
    let e = Loader::new(&r).plan(&f).unwrap_err().to_string();
    assert!(
        e.ends_with("bin.yaml: tree file is not UTF-8 text (invalid byte at offset 2)"),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
