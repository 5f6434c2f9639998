//! arbor over ROS 2 (`run-tree serve SCENE --ros2`, `run-tree TREE --ros2 SCENE`): the loop
//! closed across two processes on loopback as it is in one; a robot that falls silent fails the
//! episode and is told to hold; and a peer nobody here wrote (Eclipse Cyclone DDS's Python
//! binding, with rosbags checking the bytes against ROS 2's type definitions) drives the served
//! robot. Each test has a DDS domain of its own, so tests running at once never hear each other.

use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

use arbor::ros2::msg::{JointState, JointTrajectory, Text, TfMessage, Time};
use arbor::ros2::{Node, Ros2Qos};

use crate::fake_robot::{HOME, first_answer, planar_state, puck_at};

const SCENE: &str = "scenes/ros2/hockey.yaml";

fn run_tree(domain: u16) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_run-tree"));
    c.env("ROS_DOMAIN_ID", domain.to_string());
    c
}

/// Starts a command with its output kept for the test (`Output` through [`finish`]).
trait Piped {
    fn piped(&mut self) -> Child;
}

impl Piped for Command {
    fn piped(&mut self) -> Child {
        self.stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("run-tree starts")
    }
}

/// `run-tree serve SCENE --ros2` of the hockey scene in the background.
fn serve(domain: u16, extra: &[&str]) -> Child {
    serve_scene(domain, SCENE, extra)
}

/// `run-tree serve scene --ros2` in the background (idle 60 s: past every test's own wait).
fn serve_scene(domain: u16, scene: &str, extra: &[&str]) -> Child {
    run_tree(domain)
        .args(["serve", scene, "--ros2", "--idle-s", "60"])
        .args(extra)
        .piped()
}

fn json_of(o: &Output) -> serde_json::Value {
    serde_json::from_slice(&o.stdout).unwrap_or_else(|e| {
        panic!(
            "not a JSON report ({e}): {}\n{}",
            String::from_utf8_lossy(&o.stdout),
            String::from_utf8_lossy(&o.stderr)
        )
    })
}

/// `run-tree TREE --ros2 SCENE --json -` for a live robot (`ros2.handshake=false`, a 10 s
/// timeout: a busy machine may stall a process), with `extra` arguments.
fn live_controller(domain: u16, tree: &str, extra: &[&str]) -> Child {
    run_tree(domain)
        .args([tree, "--ros2", SCENE, "--json", "-"])
        .args([
            "--world",
            "ros2.handshake=false",
            "--world",
            "ros2.timeout_s=10",
        ])
        .args(extra)
        .piped()
}

/// Waits for a child, killing it after `limit`.
fn finish(mut child: Child, limit: Duration) -> Output {
    let start = Instant::now();
    while child.try_wait().expect("child").is_none() {
        if start.elapsed() > limit {
            let _ = child.kill();
            break;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().expect("child output")
}

/// A run over ROS 2 and the same run in one process: `run-tree serve SCENE --ros2 --episodes
/// N` in the background, `run-tree TREE --ros2 SCENE` against it, then `run-tree TREE` alone.
struct TwoWays {
    /// The served robot's stderr (its summary line).
    robot: String,
    /// The controller's JSON report.
    over: serde_json::Value,
    /// The one-process run's.
    alone: serde_json::Value,
}

fn two_ways(domain: u16, tree: &str, scene: &str, episodes: usize, seed: u64) -> TwoWays {
    let n = episodes.to_string();
    let robot = serve_scene(domain, scene, &["--episodes", &n]);
    let run = ["--episodes", &n, "--seed", &seed.to_string(), "--json", "-"];
    let over = run_tree(domain)
        .args([tree, "--ros2", scene])
        .args(run)
        // A CI machine busy with other tests may stall a process for a while: no episode is
        // to be called lost for that.
        .args(["--world", "ros2.timeout_s=10"])
        .output()
        .expect("the controller runs");
    let robot = finish(robot, Duration::from_secs(60));
    let alone = Command::new(env!("CARGO_BIN_EXE_run-tree"))
        .arg(tree)
        .args(run)
        .output()
        .expect("run-tree runs");
    let stderr = String::from_utf8_lossy(&robot.stderr).into_owned();
    assert!(robot.status.success(), "the served robot: {stderr}");
    TwoWays {
        robot: stderr,
        over: json_of(&over),
        alone: json_of(&alone),
    }
}

#[test]
fn the_hockey_hit_runs_over_ros2_between_two_processes_as_it_runs_in_one() {
    let TwoWays { robot, over, alone } = two_ways(61, "trees/hockey_hit.yaml", SCENE, 20, 11);
    assert!(robot.contains("served 20 episodes"), "{robot}");
    // The referee is the served world's own: the same scenes (episode seeds), the same checks.
    let ok = over["successes"].as_u64().unwrap();
    assert!(ok >= 19, "{ok} / 20 over ROS 2: {over}");
    for kind in ["joint_position", "joint_velocity", "ee_position"] {
        assert_eq!(over["violations"][kind], 0, "{kind} over ROS 2: {over}");
    }
    // In one process the leaves read the puck's velocity from the scene's perception chain;
    // over ROS 2 from its last two poses on /tf: an episode may part, not more.
    let alone_ok = alone["successes"].as_u64().unwrap();
    assert!(
        ok.abs_diff(alone_ok) <= 1,
        "{ok} over ROS 2, {alone_ok} in one process"
    );
    let hit = "tree/sequence[0]/hit";
    assert_eq!(
        over["subtasks"][hit]["attempts"],
        alone["subtasks"][hit]["attempts"]
    );
    // The served referee's serve outcomes reach the report: one serve an episode.
    let served: u64 = ["scored", "conceded", "stopped", "other"]
        .iter()
        .map(|k| over["serves"][k].as_u64().unwrap())
        .sum();
    assert_eq!(served, 20, "{over}");
    assert!(over["serves"]["scored"].as_u64().unwrap() >= 19, "{over}");
}

#[test]
fn the_scripted_stack_runs_over_ros2_between_two_processes_as_it_runs_in_one() {
    let TwoWays { over, alone, .. } =
        two_ways(65, "trees/stack.yaml", "scenes/ros2/stack.yaml", 20, 12);
    // The served world's referee judged each stack, its goal's `{source}` and `{target}`
    // resolved from the controller's blackboard: cubeA on cubeB, released.
    assert_eq!(over["successes"], 20, "over ROS 2: {over}");
    assert_eq!(alone["successes"], 20, "in one process: {alone}");
    // The same leaves, the same outcomes, leaf by leaf.
    assert_eq!(over["subtasks"], alone["subtasks"]);
}

/// The torque level: the served arm takes its joint torques each physics step, as a
/// `ros2_control` effort controller does, from arbor's OSC in the controller.
#[test]
fn the_scripted_stack_runs_over_ros2_at_the_torque_level() {
    let TwoWays { over, alone, .. } = two_ways(
        67,
        "trees/stack.yaml",
        "scenes/ros2/stack_torque.yaml",
        10,
        13,
    );
    assert_eq!(over["world"]["level"], "torque", "{over}");
    assert_eq!(over["successes"], 10, "over ROS 2: {over}");
    assert_eq!(over["subtasks"], alone["subtasks"]);
}

/// A robot in the test's own process: it answers the controller's reset with its state, plays
/// `periods` periods, then falls silent.
#[test]
fn a_robot_that_falls_silent_fails_the_episode_and_is_commanded_to_hold() {
    let domain = 62;
    let controller = run_tree(domain)
        .args(["trees/hockey_hit.yaml", "--ros2", SCENE, "--json", "-"])
        .args(["--world", "ros2.timeout_s=1.0"])
        .piped();
    let mut node = Node::open("silent_robot", domain, &Ros2Qos::default()).unwrap();
    let states = node.publisher::<JointState>("/joint_states").unwrap();
    let tf = node.publisher::<TfMessage>("/tf").unwrap();
    let mut episode = node.subscription::<Text>("/arbor/episode").unwrap();
    let mut command = node
        .subscription::<JointTrajectory>("/arbor/joint_trajectory")
        .unwrap();
    let request = episode
        .wait(Duration::from_secs(20))
        .unwrap()
        .expect("the controller asks for an episode");
    assert!(request.data.contains("reset"), "{}", request.data);
    first_answer(&states, &tf, &mut command, (-0.5, 0.0));
    let mut answered = 1;
    for k in 1..3 {
        let t = k as f64 * 0.02;
        tf.publish(puck_at(t, -0.5, 0.0)).unwrap();
        states.publish(planar_state(t)).unwrap();
        let c = command
            .wait(Duration::from_secs(5))
            .unwrap()
            .expect("a command answers the state");
        assert_eq!(
            c.header.stamp,
            Time::from_secs(t),
            "the command answers its state"
        );
        answered += 1;
    }
    // Silence: the controller must give up and command a hold where it last saw the arm.
    let hold = command
        .wait(Duration::from_secs(5))
        .unwrap()
        .expect("a hold command after the silence");
    let point = &hold.points[0];
    assert_eq!(point.positions, HOME, "held where last seen");
    assert!(
        point.velocities.iter().all(|v| *v == 0.0),
        "at rest: {point:?}"
    );
    let out = finish(controller, Duration::from_secs(20));
    assert_eq!(
        out.status.code(),
        Some(1),
        "the task failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report = json_of(&out);
    assert_eq!(report["successes"], 0);
    let why = report.to_string();
    assert!(why.contains("lost connection"), "{why}");
    assert!(why.contains("/joint_states"), "{why}");
    assert_eq!(answered, 3);
}

/// A live robot (a driver that knows nothing of arbor's episodes): its clock far from zero, its
/// joint states twice as fast as the control rate, its command subscription made half a second
/// after its state stream began (as a driver's may be, and as discovery on a busy machine may
/// make it seem: the 2-core CI at 55a3cc6 lost this test's hold so). The controller starts on
/// its stream once the robot listens, ticks once a control period, and ends when the tree
/// finishes, leaving the robot a hold.
#[test]
fn a_live_robot_is_controlled_from_its_stream_at_the_control_rate() {
    let domain = 66;
    let controller = live_controller(domain, "tests/fixtures/ros2/ready.yaml", &[]);
    let mut node = Node::open("live_robot", domain, &Ros2Qos::default()).unwrap();
    let states = node.publisher::<JointState>("/joint_states").unwrap();
    let tf = node.publisher::<TfMessage>("/tf").unwrap();
    let mut episode = node.subscription::<Text>("/arbor/episode").unwrap();
    let mut command = None;
    let mut commands = Vec::new();
    let mut hold = None;
    let start = Instant::now();
    let mut t = 1000.0;
    while hold.is_none() && start.elapsed() < Duration::from_secs(30) {
        tf.publish(puck_at(t, 0.5, 0.0)).unwrap();
        states.publish(planar_state(t)).unwrap();
        if command.is_none() && start.elapsed() > Duration::from_millis(500) {
            command = Some(
                node.subscription::<JointTrajectory>("/arbor/joint_trajectory")
                    .unwrap(),
            );
        }
        if let Some(command) = command.as_mut() {
            while let Some(c) = command.wait(Duration::from_millis(5)).unwrap() {
                if c.header.stamp == Time::default() {
                    hold = Some(c);
                } else {
                    commands.push(c.header.stamp.secs());
                }
            }
        }
        t += 0.01;
        std::thread::sleep(Duration::from_millis(5));
    }
    let out = finish(controller, Duration::from_secs(20));
    assert!(
        hold.is_some(),
        "no hold came; the controller said: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report = json_of(&out);
    assert_eq!(out.status.code(), Some(0), "{report}");
    assert_eq!(report["successes"], 1, "{report}");
    assert!(
        episode.take().unwrap().is_none(),
        "a live robot is asked for no episode"
    );
    let hold = hold.expect("a hold when the tree has finished");
    assert_eq!(hold.points[0].positions, HOME);
    assert!(!commands.is_empty(), "the tree ticked on the stream");
    // One tick a control period (20 ms) of the robot's clock, not one a state (10 ms).
    for w in commands.windows(2) {
        assert!(w[1] - w[0] > 0.015, "ticks {:.3} s apart", w[1] - w[0]);
    }
    assert!(commands[0] >= 1000.0, "started on the stream's clock");
}

/// A robot that publishes its state but never subscribes to the command (a command topic the
/// scene names wrong): the controller never commands into the void; it stops, naming the topic.
#[test]
fn a_robot_that_never_subscribes_to_the_command_is_refused_naming_the_topic() {
    let domain = 69;
    let controller = live_controller(domain, "tests/fixtures/ros2/ready.yaml", &[]);
    let mut controller = controller;
    let mut node = Node::open("deaf_robot", domain, &Ros2Qos::default()).unwrap();
    let states = node.publisher::<JointState>("/joint_states").unwrap();
    let tf = node.publisher::<TfMessage>("/tf").unwrap();
    let start = Instant::now();
    let mut t = 0.0;
    while controller.try_wait().unwrap().is_none() && start.elapsed() < Duration::from_secs(40) {
        tf.publish(puck_at(t, 0.5, 0.0)).unwrap();
        states.publish(planar_state(t)).unwrap();
        t += 0.02;
        std::thread::sleep(Duration::from_millis(20));
    }
    let out = finish(controller, Duration::from_secs(1));
    let said = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "refused, not killed: {said}");
    assert!(
        said.contains("nothing subscribes to `/arbor/joint_trajectory`"),
        "{said}"
    );
}

/// A stock peer's reset carries no blackboard, so the served stack cannot name its goal's
/// `{source}`: that episode is refused with why, and the robot goes on serving rather than
/// stopping on the error. The peer listens for verdicts only after its first resets were
/// refused (a reader matched late): the resent reset is answered with the verdict again.
#[test]
fn a_served_episode_whose_goal_cannot_be_named_is_refused_and_serving_goes_on() {
    let domain = 70;
    let robot = serve_scene(domain, "scenes/ros2/stack.yaml", &["--episodes", "2"]);
    let mut node = Node::open("stock_peer", domain, &Ros2Qos::default()).unwrap();
    let episode = node.publisher::<Text>("/arbor/episode").unwrap();
    let reset = || Text {
        data: r#"{"reset": {"index": 0, "seed": 5, "ticks_reported": false}}"#.into(),
    };
    for _ in 0..5 {
        episode.publish(reset()).unwrap();
        std::thread::sleep(Duration::from_millis(200));
    }
    let mut verdict = node.subscription::<Text>("/arbor/verdict").unwrap();
    let start = Instant::now();
    let mut said = None;
    while said.is_none() && start.elapsed() < Duration::from_secs(30) {
        episode.publish(reset()).unwrap();
        said = verdict.wait(Duration::from_millis(200)).unwrap();
    }
    let said = said.expect("a verdict for the refused episode");
    let v: serde_json::Value = serde_json::from_str(&said.data).unwrap();
    assert_eq!(v["episode"], 0);
    assert_eq!(v["success"], false);
    let why = v["refused"].as_str().expect("refused, with why");
    assert!(why.contains("{source}"), "names the missing key: {why}");
    episode
        .publish(Text {
            data: r#""stop""#.into(),
        })
        .unwrap();
    let out = finish(robot, Duration::from_secs(10));
    let summary = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "serving ended well: {summary}");
    assert!(summary.contains("1 refused"), "{summary}");
}

/// A robot whose own goal names a blackboard string the controller's tree does not have (its
/// scene file not the controller's: `{payload}`): the robot refuses each episode, and the
/// controller's report lists each as giving no result, with the robot's why; the run goes on
/// to its last episode rather than stopping at the first. (The controller's own loader refuses
/// a tree that lacks what its own scene's goal names, before any episode.)
#[test]
fn episodes_the_robot_refuses_are_reported_with_why_and_the_run_goes_on() {
    let domain = 71;
    let robot = serve_scene(
        domain,
        "scenes/ros2/stack.yaml",
        &[
            "--episodes",
            "2",
            "--world",
            "goal.condition.all=~",
            "--world",
            r#"goal.condition.on_top={object: "{payload}", on: cubeB}"#,
        ],
    );
    let out = run_tree(domain)
        .args(["trees/stack.yaml", "--ros2", "scenes/ros2/stack.yaml"])
        .args(["--episodes", "2", "--json", "-"])
        .output()
        .expect("the controller runs");
    let report = json_of(&out);
    assert_eq!(out.status.code(), Some(1), "ran, and failed: {report}");
    assert_eq!(report["successes"], 0);
    let errors = report["errors"].as_array().expect("errors").clone();
    assert_eq!(errors.len(), 2, "{report}");
    for (i, e) in errors.iter().enumerate() {
        assert_eq!(e["episode"], i);
        let why = e["message"].as_str().unwrap();
        assert!(
            why.contains("the robot refused it") && why.contains("{payload}"),
            "{why}"
        );
    }
    let served = finish(robot, Duration::from_secs(10));
    assert!(String::from_utf8_lossy(&served.stderr).contains("2 refused"));
}

/// A scene whose `ros2.joints` name joints the robot's joint state does not have (the most
/// common slip in connecting a driver): the controller stops at the first state, naming the
/// joint, the field and the joints the robot has; the served robot hears no command.
#[test]
fn joint_names_the_robot_does_not_have_are_refused_naming_them() {
    let domain = 72;
    let robot = serve(domain, &[]);
    let out = run_tree(domain)
        .args(["trees/hockey_hit.yaml", "--ros2", SCENE])
        .args(["--world", "ros2.joints=[j1, j2, j3]"])
        .output()
        .expect("the controller runs");
    let said = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{said}");
    for part in ["no joint `j1`", "`ros2.joints`", "planar_robot_1/joint_1"] {
        assert!(said.contains(part), "{part}: {said}");
    }
    let mut robot = robot;
    let _ = robot.kill();
    let _ = robot.wait();
}

/// `--tick-log` over ROS 2 writes the first episode's status changes as for a run in arbor's
/// world (the hit runs, then succeeds); a flag that needs arbor's own world is refused.
#[test]
fn a_run_over_ros2_writes_its_tick_log_and_refuses_a_plot() {
    let domain = 73;
    let robot = serve(domain, &[]);
    let dir = std::env::temp_dir().join(format!("arbor-ros2-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let log = dir.join("ticks.jsonl");
    let out = run_tree(domain)
        .args([
            "trees/hockey_hit.yaml",
            "--ros2",
            SCENE,
            "--stop-robot",
            "--tick-log",
        ])
        .arg(&log)
        .output()
        .expect("the controller runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&log).expect("the tick log is written");
    let lines: Vec<serde_json::Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines[0]["tree"], "trees/hockey_hit.yaml");
    assert_eq!(lines[0]["episode"], 0);
    let hit = |to: &str| {
        lines
            .iter()
            .any(|l| l["node"].as_str().is_some_and(|n| n.ends_with("/hit")) && l["to"] == to)
    };
    assert!(hit("running") && hit("success"), "{text}");
    let _ = finish(robot, Duration::from_secs(10));
    let refused = run_tree(domain)
        .args(["trees/hockey_hit.yaml", "--ros2", SCENE, "--plot"])
        .arg(&dir)
        .output()
        .unwrap();
    assert_eq!(refused.status.code(), Some(2));
    let said = String::from_utf8_lossy(&refused.stderr);
    assert!(said.contains("--plot") && said.contains("--ros2"), "{said}");
}

/// A live robot whose `/clock` runs twice as fast as its joint states' stamps (a simulator
/// stepping 20 ms a frame, its joint state broadcaster stamping 10 ms): with
/// `ros2.follow_clock` the tree ticks once per 20 ms of the clock, so every joint state is
/// answered. Its clock starts three frames late, which the first tick waits for.
#[test]
fn a_live_robot_s_clock_sets_the_ticks_when_followed() {
    let domain = 68;
    let controller = live_controller(
        domain,
        "tests/fixtures/ros2/ready_long.yaml",
        &["--world", "ros2.follow_clock=true"],
    );
    let mut node = Node::open("clocked_robot", domain, &Ros2Qos::default()).unwrap();
    let states = node.publisher::<JointState>("/joint_states").unwrap();
    let clock = node.publisher::<arbor::ros2::msg::Clock>("/clock").unwrap();
    let tf = node.publisher::<TfMessage>("/tf").unwrap();
    let mut command = node
        .subscription::<JointTrajectory>("/arbor/joint_trajectory")
        .unwrap();
    let mut answered = Vec::new();
    let start = Instant::now();
    let mut k = 0u32;
    while answered.len() < 12 && start.elapsed() < Duration::from_secs(30) {
        let (t_clock, t_state) = (100.0 + 0.02 * k as f64, 500.0 + 0.01 * k as f64);
        tf.publish(puck_at(t_state, 0.5, 0.0)).unwrap();
        // The clock starts three frames after the joint states (a simulator's bridge that
        // comes up later): the first tick must wait for it, not take the joint state's stamp.
        if k >= 3 {
            clock
                .publish(arbor::ros2::msg::Clock {
                    clock: Time::from_secs(t_clock),
                })
                .unwrap();
        }
        states.publish(planar_state(t_state)).unwrap();
        // Each frame is given a while to be answered; on a busy machine an answer may come
        // late, and the tick then takes the latest state.
        let deadline = Instant::now() + Duration::from_millis(100);
        while let Some(c) = command
            .wait(deadline.saturating_duration_since(Instant::now()))
            .unwrap()
        {
            if c.header.stamp != Time::default() {
                answered.push(c.header.stamp.secs());
                if c.header.stamp == Time::from_secs(t_state) {
                    break;
                }
            }
        }
        k += 1;
    }
    let mut controller = controller;
    let _ = controller.kill();
    let out = controller
        .wait_with_output()
        .expect("the controller's output");
    assert!(
        answered.len() >= 12,
        "answered {answered:?}; the controller said: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    // Ticking on the stamps, the controller could answer no two states 10 ms apart (a tick
    // needs three quarters of a 20 ms period of them); ticking on the clock, which runs 20 ms
    // a frame, it answers consecutive states, but where the machine made it late.
    let gaps: Vec<f64> = answered.windows(2).map(|w| w[1] - w[0]).collect();
    let next = gaps.iter().filter(|g| (**g - 0.01).abs() < 1e-6).count();
    assert!(2 * next >= gaps.len(), "answered {answered:?}");
}

#[test]
fn cyclone_dds_drives_the_served_robot_and_rosbags_reads_its_bytes() {
    let domain = 63;
    let robot = serve(domain, &[]);
    let py = crate::pyenv::ros2_python();
    let peer = Command::new(py)
        .arg("python/arbor/tools/ros2_peer.py")
        .args([
            "--seed",
            "3",
            "--periods",
            "50",
            "--joint",
            "0",
            "--move",
            "0.2",
        ])
        .env("ROS_DOMAIN_ID", domain.to_string())
        .output()
        .expect("the peer runs");
    let robot = finish(robot, Duration::from_secs(20));
    assert!(
        peer.status.success(),
        "{}\n{}",
        String::from_utf8_lossy(&peer.stdout),
        String::from_utf8_lossy(&peer.stderr)
    );
    let v = json_of(&peer);
    assert!(
        robot.status.success(),
        "{}",
        String::from_utf8_lossy(&robot.stderr)
    );
    assert_eq!(v["states_checked"], 50, "{v}");
    assert_eq!(
        v["mismatches"],
        serde_json::json!([]),
        "rosbags read arbor's JointState: {v}"
    );
    assert_eq!(v["sent_bytes_match_rosbags"], true, "{v}");
    assert_eq!(
        v["names"],
        serde_json::json!([
            "planar_robot_1/joint_1",
            "planar_robot_1/joint_2",
            "planar_robot_1/joint_3"
        ])
    );
    let q0: Vec<f64> = serde_json::from_value(v["q0"].clone()).unwrap();
    let q1: Vec<f64> = serde_json::from_value(v["q_end"].clone()).unwrap();
    // The peer ramped joint 1 by 0.2 rad and held the others: the served arm's PD followed.
    assert!(
        (q1[0] - q0[0] - 0.2).abs() < 0.01,
        "joint 1 moved {:.4} rad",
        q1[0] - q0[0]
    );
    for j in 1..3 {
        assert!(
            (q1[j] - q0[j]).abs() < 0.005,
            "joint {} moved {:.4}",
            j + 1,
            q1[j] - q0[j]
        );
    }
}

#[test]
fn a_scene_whose_ros2_section_is_wrong_is_refused_naming_the_field() {
    let o = run_tree(64)
        .args(["trees/hockey_hit.yaml", "--ros2", SCENE])
        .args(["--world", "ros2.command=arbor/relative"])
        .output()
        .expect("run-tree runs");
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("ros2.command"), "{err}");
    assert!(err.contains("starting with `/`"), "{err}");
}
