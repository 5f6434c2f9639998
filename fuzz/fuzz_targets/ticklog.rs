//! The tick-log parser behind `replay` and `diff`: the input is one log, or two logs split at a
//! NUL byte (JSON text never holds one); each is parsed, and two that parse are compared.
#![no_main]

// Links the allocation limit in.
extern crate arbor_fuzz;

use arbor::record::{first_divergence, parse_tick_log};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let (a, b) = text.split_once('\0').unwrap_or((text, text));
    let (Ok(la), Ok(lb)) = (parse_tick_log(a, "a.jsonl"), parse_tick_log(b, "b.jsonl")) else {
        return;
    };
    let d = first_divergence(&la, &lb);
    if a == b {
        assert!(d.is_none(), "a log differs from itself: {d:?}");
    }
    let _ = first_divergence(&lb, &la);
});
