//! Loading a learned leaf's model (`learn::OnnxPolicy::load`): the `.onnx` file, its
//! `.onnx.data` external weights and its `.norm.json` stats, then one inference, as the leaf's
//! first tick runs it. The input is framed (fuzz/seeds.py writes seeds this way):
//!
//! | bytes | what |
//! | --- | --- |
//! | 1 | observation width the leaf declares |
//! | 1 | action width |
//! | 1 | flags: bit 0 writes `m.onnx.data`, bit 1 writes `m.norm.json` |
//! | 4 + n | `m.onnx`: length (u32, little-endian, cut to what is left), bytes |
//! | 4 + n | `m.onnx.data`: the same |
//! | rest | `m.norm.json` |
#![no_main]

use std::sync::Arc;

use arbor::learn::OnnxPolicy;
use libfuzzer_sys::fuzz_target;

fn take<'a>(data: &mut &'a [u8]) -> &'a [u8] {
    let mut len = [0u8; 4];
    let n = data.len().min(4);
    len[..n].copy_from_slice(&data[..n]);
    *data = &data[n..];
    let n = (u32::from_le_bytes(len) as usize).min(data.len());
    let (head, tail) = data.split_at(n);
    *data = tail;
    head
}

fuzz_target!(init: {
    // The loader catches a panic inside tract and returns it as the model's error; libFuzzer's
    // hook would abort first. A panic that escapes still fails the input (libfuzzer-sys aborts).
    // The message only: symbolising a backtrace (RUST_BACKTRACE) keeps ~170 MB of debug info.
    std::panic::set_hook(Box::new(|info| eprintln!("{info}")));
}, |data: &[u8]| {
    let [inputs, outputs, flags, ref rest @ ..] = *data else {
        return;
    };
    let mut rest = rest;
    let onnx = take(&mut rest);
    let sidecar = take(&mut rest);
    let norm = rest;
    let dir = arbor_fuzz::scratch().join("onnx");
    let _ = std::fs::create_dir_all(&dir);
    let model = dir.join("m.onnx");
    arbor_fuzz::put(&model, onnx);
    for (bit, name, bytes) in [(1, "m.onnx.data", sidecar), (2, "m.norm.json", norm)] {
        let p = dir.join(name);
        if flags & bit != 0 {
            arbor_fuzz::put(&p, bytes);
        } else {
            let _ = std::fs::remove_file(&p);
        }
    }
    let (inputs, outputs) = (inputs as usize, outputs as usize);
    let Ok(policy) = OnnxPolicy::load(&model, inputs, "observation", outputs, "action") else {
        return;
    };
    let policy = Arc::new(policy);
    let Ok(mut session) = policy.session() else {
        return;
    };
    if let Ok(a) = session.run(&vec![0.0; inputs]) {
        assert_eq!(a.len(), outputs, "an action of the declared width");
    }
});
