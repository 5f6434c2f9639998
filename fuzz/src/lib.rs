//! What the fuzz targets share: a scratch copy of the shipped files, made once per process, so
//! a fuzzed tree or scene can include, name and build on the real ones.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// The repository the fuzz crate sits in.
pub fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("fuzz/ is inside the repository")
        .to_path_buf()
}

/// A scratch folder (under `/dev/shm`, or `$TMPDIR` when set) holding copies of `trees/`,
/// `scenes/`, `robots/` and `models/`, laid out as in the repository, so `../scenes/stack.yaml`
/// from a tree resolves. One per target: run one process of a target at a time.
pub fn scratch() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        // In memory if it can be: on ext4, rewriting a file flushes it on close, 3 ms an input.
        let shm = Path::new("/dev/shm");
        let base = if shm.is_dir() && std::env::var_os("TMPDIR").is_none() {
            shm.to_path_buf()
        } else {
            std::env::temp_dir()
        };
        // Named by the target, not the process: an input naming a scratch path (the fuzzer
        // learns them from comparisons) still means the same file when it is run again.
        let target = std::env::current_exe()
            .ok()
            .and_then(|p| p.file_stem().map(|s| s.to_string_lossy().into_owned()))
            .unwrap_or_else(|| "target".into());
        let dir = base.join(format!("arbor-fuzz-{target}"));
        let _ = std::fs::remove_dir_all(&dir);
        for sub in ["trees", "scenes", "robots", "models"] {
            let to = dir.join(sub);
            std::fs::create_dir_all(&to).expect("scratch folder");
            for e in std::fs::read_dir(repo().join(sub)).expect("shipped folder") {
                let p = e.expect("entry").path();
                if p.is_file() {
                    std::fs::copy(&p, to.join(p.file_name().expect("name"))).expect("copy");
                }
            }
        }
        dir
    })
}

/// Writes `bytes` to `path`, which the target owns.
pub fn put(path: &Path, bytes: &[u8]) {
    std::fs::write(path, bytes).expect("scratch write");
}

/// The allocation limit, as libFuzzer's `-malloc_limit_mb=256`, which only a sanitizer's
/// allocator enforces: this one holds in a build without one (`-s none`), too.
/// `ARBOR_FUZZ_MALLOC_LIMIT_MB` lowers it, to find what grows the memory.
pub const MALLOC_LIMIT: usize = 256 << 20;

fn limit() -> usize {
    use std::sync::atomic::{AtomicUsize, Ordering};
    // 0: not read yet. Reading the variable allocates, so it is read with the limit at its most.
    static LIMIT: AtomicUsize = AtomicUsize::new(0);
    match LIMIT.load(Ordering::Relaxed) {
        0 => {
            LIMIT.store(MALLOC_LIMIT, Ordering::Relaxed);
            let mb = std::env::var("ARBOR_FUZZ_MALLOC_LIMIT_MB")
                .ok()
                .and_then(|v| v.parse::<usize>().ok())
                .map_or(MALLOC_LIMIT, |mb| (mb << 20).min(MALLOC_LIMIT));
            LIMIT.store(mb, Ordering::Relaxed);
            mb
        }
        l => l,
    }
}

/// The system allocator, aborting (a crash libFuzzer saves) on any single allocation over
/// [`MALLOC_LIMIT`]: a loader must refuse such input before it asks for the memory.
pub struct Limited;

#[cold]
fn too_big(size: usize) -> ! {
    use std::io::Write as _;
    // No allocation from here: a fixed buffer, then the unbuffered stderr.
    let mut buf = [0u8; 96];
    let mut w = &mut buf[..];
    let _ = write!(
        w,
        "\n==arbor-fuzz== malloc({size}) over the limit of {} bytes\n",
        limit()
    );
    let n = 96 - w.len();
    let _ = std::io::stderr().write_all(&buf[..n]);
    std::process::abort()
}

// SAFETY: forwards to the system allocator unchanged; only refuses sizes first.
unsafe impl std::alloc::GlobalAlloc for Limited {
    unsafe fn alloc(&self, l: std::alloc::Layout) -> *mut u8 {
        if l.size() > limit() {
            too_big(l.size());
        }
        unsafe { std::alloc::System.alloc(l) }
    }
    unsafe fn alloc_zeroed(&self, l: std::alloc::Layout) -> *mut u8 {
        if l.size() > limit() {
            too_big(l.size());
        }
        unsafe { std::alloc::System.alloc_zeroed(l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: std::alloc::Layout, new: usize) -> *mut u8 {
        if new > limit() {
            too_big(new);
        }
        unsafe { std::alloc::System.realloc(p, l, new) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: std::alloc::Layout) {
        unsafe { std::alloc::System.dealloc(p, l) }
    }
}

#[global_allocator]
static ALLOC: Limited = Limited;
