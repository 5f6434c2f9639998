//! 3-D recordings read back the way a viewer reads them (the `mcap` crate): every topic, one
//! message a control step on the simulated clock, and a brick where the simulation had it.

use std::collections::BTreeMap;
use std::path::Path;

use arbor::run::{Keep, episode, load_arm, load_hockey};
use foxglove::Decode;
use foxglove::messages::{FrameTransforms, SceneUpdate};

fn messages(path: &Path) -> BTreeMap<String, Vec<(u64, Vec<u8>)>> {
    let bytes = std::fs::read(path).unwrap();
    let mut out: BTreeMap<String, Vec<(u64, Vec<u8>)>> = BTreeMap::new();
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        out.entry(m.channel.topic.clone())
            .or_default()
            .push((m.log_time, m.data.into_owned()));
    }
    out
}

fn nanos(t: f64) -> u64 {
    (t * 1e9).round() as u64
}

#[test]
fn a_stacking_recording_has_every_topic_and_the_brick_where_the_simulation_had_it() {
    let s = load_arm(Path::new("trees/stack.yaml"), &[]).unwrap();
    let (plan, registry, config, model) = (&s.plan, &s.registry, &s.config, s.model.clone());
    let dir = std::env::temp_dir().join(format!("arbor-record-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("stack.mcap");
    let keep = Keep {
        recording: arbor::run::Recording {
            mcap: Some(path.clone()),
            ..Default::default()
        },
        ticks: true,
        ..Keep::default()
    };
    let rec = episode(plan, registry, config, model.clone(), 0, 5, keep).unwrap();
    assert!(rec.success);
    // The same episode again, traced: the simulation's own cube positions each step.
    let keep = Keep {
        trace: true,
        ..Keep::default()
    };
    let traced = episode(plan, registry, config, model, 0, 5, keep).unwrap();
    let trace = traced.trace.unwrap();

    let m = messages(&path);
    let topics: Vec<&str> = m.keys().map(String::as_str).collect();
    let mut want: Vec<&str> = arbor::record::TOPICS.iter().map(|(t, _)| *t).collect();
    want.sort_unstable();
    assert_eq!(topics, want);

    // One message a control step on every per-step topic, from t = 0 to the episode's end,
    // stamped with simulated time.
    let tf = &m["/tf"];
    let stamps: Vec<u64> = tf.iter().map(|(t, _)| *t).collect();
    let steps: Vec<u64> = trace.t_s.iter().map(|&t| nanos(t)).collect();
    assert_eq!(
        stamps, steps,
        "the start and every control step, at simulated time"
    );
    for topic in ["/joint_states", "/tool/target", "/tool/actual"] {
        assert_eq!(m[topic].len(), tf.len(), "{topic}");
    }
    assert_eq!(tf[0].0, 0);
    assert_eq!(tf.last().unwrap().0, nanos(rec.sim_s));
    assert_eq!(m["/scene"].len(), 1);
    let changes = rec.tick_log.as_ref().unwrap().transitions.len();
    assert_eq!(m["/tree"].len(), changes, "a log line per status change");

    // The scene draws the table, both cubes and the robot's links.
    let scene = SceneUpdate::decode(&m["/scene"][0].1[..]).unwrap();
    let ids: Vec<&str> = scene.entities.iter().map(|e| e.id.as_str()).collect();
    for id in ["table", "cubeA", "cubeB"] {
        assert!(ids.contains(&id), "{id} in {ids:?}");
    }
    assert!(scene.entities.len() > 8, "robot links too: {ids:?}");

    // cubeA's recorded frame is where the simulation had it, at a few steps.
    let a = trace.names.iter().position(|n| n == "cubeA").unwrap();
    for k in [3, trace.t_s.len() / 2, trace.t_s.len() - 1] {
        let (t, data) = tf
            .iter()
            .find(|(t, _)| *t == nanos(trace.t_s[k]))
            .unwrap_or_else(|| panic!("a /tf at {} s", trace.t_s[k]));
        let msg = FrameTransforms::decode(&data[..]).unwrap();
        let cube = msg
            .transforms
            .iter()
            .find(|f| f.child_frame_id == "cubeA")
            .unwrap();
        let p = cube.translation.unwrap();
        let want = trace.objects[a][k];
        let err =
            ((p.x - want[0]).powi(2) + (p.y - want[1]).powi(2) + (p.z - want[2]).powi(2)).sqrt();
        assert!(err < 1e-9, "t {t} ns: recorded {p:?}, simulated {want:?}");
    }
    let js: serde_json::Value = serde_json::from_slice(&m["/joint_states"][5].1).unwrap();
    let n = js["name"].as_array().unwrap().len();
    assert!(n >= 7, "{js}");
    for k in ["position", "velocity", "effort"] {
        assert_eq!(js[k].as_array().unwrap().len(), n, "{k}");
    }
}

/// Seed 3's episode of the hit tree, keeping `keep`.
fn hit_episode(keep: Keep) -> arbor::run::EpisodeOf<arbor::task::HockeyEnv> {
    let s = load_hockey(Path::new("trees/hockey_hit.yaml"), &[]).unwrap();
    episode(&s.plan, &s.registry, &s.config, s.model.clone(), 0, 3, keep).unwrap()
}

#[test]
fn a_hockey_recording_draws_the_puck_mallet_and_rims() {
    let path = std::env::temp_dir().join(format!("arbor-hockey-{}.mcap", std::process::id()));
    let e = hit_episode(Keep {
        recording: arbor::run::Recording {
            mcap: Some(path.clone()),
            ..Default::default()
        },
        ..Keep::default()
    });
    let m = messages(&path);
    assert_eq!(m["/tf"].len() as u64, e.ticks + 1);
    let scene = SceneUpdate::decode(&m["/scene"][0].1[..]).unwrap();
    let ids: Vec<&str> = scene.entities.iter().map(|e| e.id.as_str()).collect();
    assert!(ids.contains(&"puck"), "{ids:?}");
    assert_eq!(
        ids.iter().filter(|i| i.starts_with("rim")).count(),
        6,
        "{ids:?}"
    );
    let mallet = scene
        .entities
        .iter()
        .find(|e| !e.spheres.is_empty() && e.id != "puck")
        .expect("the mallet is a sphere on a robot link");
    assert!(mallet.frame_locked);
}

/// With the `rerun` feature: the same episode as an `.rrd` file, framed as Rerun's format
/// (`RRF2`). The viewer check is a developer's: `pip install rerun-sdk==0.36.3`, `rerun FILE`.
#[cfg(feature = "rerun")]
#[test]
fn a_rerun_recording_is_written_whole() {
    let path = std::env::temp_dir().join(format!("arbor-hockey-{}.rrd", std::process::id()));
    let e = hit_episode(Keep {
        recording: arbor::run::Recording {
            rrd: Some(path.clone()),
            ..Default::default()
        },
        ..Keep::default()
    });
    assert_eq!(e.recordings, vec![path.clone()]);
    let bytes = std::fs::read(&path).unwrap();
    assert_eq!(&bytes[..4], b"RRF2");
    assert!(bytes.len() > 10_000, "{} bytes", bytes.len());
}
