//! The HTML replay (`run-tree --html DIR`) opened the way a person opens it: in a browser.
//! Headless Chromium (Debian's `chromium`) loads `episode_0.html#t=…` from disk with the network
//! off; the page must load without an error, name the leaf that the tick log says was running at
//! that moment, and draw different frames where the robot moved. Without Chromium the browser
//! checks are skipped, unless `ARBOR_REQUIRE_CHROMIUM=1` (as `.ci/run` sets) makes them required.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

fn run_tree(args: &[&str]) {
    let out = Command::new(env!("CARGO_BIN_EXE_run-tree"))
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "run-tree {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn chromium() -> Option<PathBuf> {
    let found = ["/usr/bin/chromium", "/usr/bin/chromium-browser"]
        .into_iter()
        .map(PathBuf::from)
        .find(|p| p.exists());
    if found.is_none() && std::env::var("ARBOR_REQUIRE_CHROMIUM").is_ok_and(|v| v == "1") {
        panic!("ARBOR_REQUIRE_CHROMIUM=1 but no chromium in /usr/bin");
    }
    found
}

/// Chromium headless on a local page, as a machine with no network runs it.
fn browse(chrome: &Path, dir: &Path, url: &str, what: &[&str]) -> (String, String) {
    let profile = dir.join(format!(
        "profile-{}",
        what.join("-").replace(['=', '/', '.'], "_")
    ));
    let out = Command::new(chrome)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--enable-logging=stderr",
            "--v=0",
            "--window-size=1280,720",
            "--virtual-time-budget=3000",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(what)
        .arg(url)
        .output()
        .unwrap();
    assert!(out.status.success(), "chromium {what:?} {url} failed");
    (
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The deepest running node at time t, replayed from the tick log's transitions.
fn running_leaf(tick_log: &str, t: f64) -> String {
    let mut state: BTreeMap<String, String> = BTreeMap::new();
    for line in tick_log.lines() {
        let v: serde_json::Value = serde_json::from_str(line).unwrap();
        let (Some(node), Some(to), Some(ts)) =
            (v["node"].as_str(), v["to"].as_str(), v["t_s"].as_f64())
        else {
            continue;
        };
        if ts > t {
            break;
        }
        state.insert(node.to_string(), to.to_string());
    }
    let running: Vec<&String> = state
        .iter()
        .filter(|(_, s)| *s == "running")
        .map(|(n, _)| n)
        .collect();
    let leaves: Vec<&&String> = running
        .iter()
        // A child's path is its parent's, then `/kind` or `[i]/kind`.
        .filter(|n| {
            !running
                .iter()
                .any(|m| m.starts_with(&format!("{n}/")) || m.starts_with(&format!("{n}[")))
        })
        .collect();
    assert_eq!(leaves.len(), 1, "one running leaf at {t} s: {leaves:?}");
    leaves[0].to_string()
}

fn attribute(dom: &str, name: &str) -> Option<String> {
    let at = dom.find(&format!("{name}=\""))? + name.len() + 2;
    Some(dom[at..at + dom[at..].find('"')?].to_string())
}

fn pixels(png_path: &Path) -> (u32, u32, Vec<u8>) {
    let decoder = png::Decoder::new(std::io::BufReader::new(
        std::fs::File::open(png_path).unwrap(),
    ));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

#[test]
fn the_html_replay_plays_in_a_browser_and_names_the_running_leaf() {
    let dir = std::env::temp_dir().join(format!("arbor-html-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let html_dir = dir.join("html");
    let tick_log = dir.join("ticks.jsonl");
    run_tree(&[
        "trees/stack.yaml",
        "--episodes",
        "1",
        "--html",
        html_dir.to_str().unwrap(),
        "--tick-log",
        tick_log.to_str().unwrap(),
    ]);
    let page_path = html_dir.join("episode_0.html");
    let page = std::fs::read_to_string(&page_path).unwrap();
    // One self-contained file: nothing fetched, well under 3 MB.
    assert!(page.len() < 3_000_000, "{} bytes", page.len());
    for remote in ["http://", "https://", "<link", " src="] {
        assert!(!page.contains(remote), "the page refers to `{remote}`");
    }
    let Some(chrome) = chromium() else {
        eprintln!("no chromium: the browser checks are skipped");
        return;
    };
    let log = std::fs::read_to_string(&tick_log).unwrap();
    let url = |t: f64| format!("file://{}#t={t}", page_path.display());

    for t in [0.5, 2.5] {
        let (dom, stderr) = browse(&chrome, &dir, &url(t), &["--dump-dom"]);
        assert_eq!(
            attribute(&dom, "data-ready").as_deref(),
            Some("1"),
            "the page's script ran to its end"
        );
        assert_eq!(
            attribute(&dom, "data-error"),
            None,
            "a script error at t = {t}"
        );
        assert!(!stderr.contains("Uncaught"), "console: {stderr}");
        assert_eq!(
            attribute(&dom, "data-t").as_deref(),
            Some(format!("{t:.3}").as_str()),
            "paused at #t"
        );
        let leaf = running_leaf(&log, t);
        assert_eq!(
            attribute(&dom, "data-running-leaf"),
            Some(leaf.clone()),
            "at {t} s"
        );
        // The panel's row for that leaf is marked.
        let name = leaf.rsplit('/').next().unwrap();
        assert!(
            dom.contains(&format!("data-path=\"{leaf}\" class=\"running leaf-now\""))
                || dom.contains(&format!("class=\"running leaf-now\" data-path=\"{leaf}\"")),
            "the tree panel marks {name} as the running leaf at {t} s"
        );
    }

    // Frames at two moments differ in the 3-D view, where the arm moved between them.
    let shots: Vec<PathBuf> = [0.5, 2.5]
        .iter()
        .map(|t| {
            let png = dir.join(format!("t{t}.png"));
            browse(
                &chrome,
                &dir,
                &url(*t),
                &[&format!("--screenshot={}", png.display())],
            );
            png
        })
        .collect();
    let (w, h, a) = pixels(&shots[0]);
    let (w2, h2, b) = pixels(&shots[1]);
    assert_eq!((w, h), (w2, h2));
    let channels = a.len() / (w * h) as usize;
    let view_w = (w * 2 / 3) as usize; // the canvas is the page's left part
    let mut differ = 0;
    for y in 0..(h as usize * 8 / 10) {
        for x in 0..view_w {
            let i = (y * w as usize + x) * channels;
            if a[i..i + 3] != b[i..i + 3] {
                differ += 1;
            }
        }
    }
    assert!(
        differ > 2_000,
        "only {differ} pixels of the 3-D view changed between 0.5 s and 2.5 s"
    );
}
