//! Latency of arbor over ROS 2 on loopback, at the hockey arm's 50 Hz: the round trip from a
//! joint state (with the puck's pose on /tf) to the command it caused, through a controller in
//! another process (`run-tree trees/hockey_hit.yaml --ros2 scenes/ros2/hockey.yaml`: the DDS
//! hops, the observation, one tick of the tree, the control layer). The baseline, measured in
//! the same run: the bare DDS round trip, a JointState echoed by a second node of this process.
//! Median and 99th percentile of 500 round trips paced at 50 Hz are printed beside criterion's
//! unpaced estimates.

use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use arbor::ros2::msg::{JointState, JointTrajectory, Text, TfMessage, Time};
use arbor::ros2::{Node, Publisher, Ros2Qos, Subscription};
use criterion::{Criterion, criterion_group, criterion_main};

#[path = "../tests/fake_robot.rs"]
mod fake_robot;
use fake_robot::{first_answer, planar_state, puck_at};

const DOMAIN: u16 = 90;

struct Robot {
    states: Publisher<JointState>,
    tf: Publisher<TfMessage>,
    commands: Subscription<JointTrajectory>,
    _episode: Subscription<Text>,
    t: f64,
    _node: Node,
    controller: Child,
}

impl Robot {
    /// A robot in this process and the controller in another, through the first state (its
    /// answer sought until it comes, as the served robot's is).
    fn start() -> Robot {
        let controller = Command::new(env!("CARGO_BIN_EXE_run-tree"))
            .args(["trees/hockey_hit.yaml", "--ros2", "scenes/ros2/hockey.yaml"])
            .args(["--world", "ros2.timeout_s=60"])
            .env("ROS_DOMAIN_ID", DOMAIN.to_string())
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("the controller starts");
        let mut node = Node::open("bench_robot", DOMAIN, &Ros2Qos::default()).unwrap();
        let mut episode = node.subscription::<Text>("/arbor/episode").unwrap();
        let states = node.publisher("/joint_states").unwrap();
        let tf = node.publisher("/tf").unwrap();
        let mut commands = node.subscription("/arbor/joint_trajectory").unwrap();
        episode
            .wait(Duration::from_secs(30))
            .unwrap()
            .expect("the controller asks for an episode");
        first_answer(&states, &tf, &mut commands, (-0.4, 0.1));
        Robot {
            states,
            tf,
            commands,
            _episode: episode,
            t: 0.02,
            _node: node,
            controller,
        }
    }

    /// One period: the state out, its command back.
    fn round_trip(&mut self) -> Duration {
        let stamp = Time::from_secs(self.t);
        let start = Instant::now();
        self.tf.publish(puck_at(self.t, -0.4, 0.1)).unwrap();
        self.states.publish(planar_state(self.t)).unwrap();
        loop {
            let c = self
                .commands
                .wait(Duration::from_secs(10))
                .unwrap()
                .expect("a command answers the state");
            if c.header.stamp == stamp {
                break;
            }
        }
        self.t += 0.02;
        start.elapsed()
    }
}

impl Drop for Robot {
    fn drop(&mut self) {
        let _ = self.controller.kill();
        let _ = self.controller.wait();
    }
}

/// Two nodes of this process, one echoing the other's joint states.
fn echo_pair() -> (
    Publisher<JointState>,
    Subscription<JointState>,
    std::thread::JoinHandle<()>,
    std::sync::Arc<std::sync::atomic::AtomicBool>,
) {
    let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    let flag = stop.clone();
    let echo = std::thread::spawn(move || {
        let mut node = Node::open("bench_echo", DOMAIN + 1, &Ros2Qos::default()).unwrap();
        let mut sub = node.subscription::<JointState>("/ping").unwrap();
        let publ = node.publisher::<JointState>("/pong").unwrap();
        while !flag.load(std::sync::atomic::Ordering::Relaxed) {
            if let Some(m) = sub.wait(Duration::from_millis(50)).unwrap() {
                publ.publish(m).unwrap();
            }
        }
    });
    let mut node = Node::open("bench_ping", DOMAIN + 1, &Ros2Qos::default()).unwrap();
    let publ = node.publisher::<JointState>("/ping").unwrap();
    let mut sub = node.subscription::<JointState>("/pong").unwrap();
    // Discovery: ping until the echo answers.
    loop {
        publ.publish(planar_state(0.0)).unwrap();
        if sub.wait(Duration::from_millis(100)).unwrap().is_some() {
            break;
        }
    }
    std::mem::forget(node);
    (publ, sub, echo, stop)
}

fn percentiles(mut d: Vec<Duration>) -> (f64, f64) {
    d.sort();
    let ms = |x: Duration| x.as_secs_f64() * 1e3;
    (ms(d[d.len() / 2]), ms(d[d.len() * 99 / 100]))
}

fn paced<F: FnMut() -> Duration>(mut f: F) -> Vec<Duration> {
    let period = Duration::from_millis(20);
    let mut next = Instant::now();
    (0..500)
        .map(|_| {
            std::thread::sleep(next.saturating_duration_since(Instant::now()));
            next += period;
            f()
        })
        .collect()
}

fn ros2(c: &mut Criterion) {
    let (ping, mut pong, echo, stop) = echo_pair();
    let mut t = 0.0;
    let mut bare = move || {
        t += 0.02;
        let start = Instant::now();
        ping.publish(planar_state(t)).unwrap();
        loop {
            let m = pong.wait(Duration::from_secs(10)).unwrap().expect("echo");
            if m.header.stamp == Time::from_secs(t) {
                return start.elapsed();
            }
        }
    };
    let (p50, p99) = percentiles(paced(&mut bare));
    eprintln!(
        "ros2/dds_round_trip at 50 Hz: median {p50:.3} ms, p99 {p99:.3} ms (500 round trips)"
    );
    c.bench_function("ros2/dds_round_trip", |b| {
        b.iter_custom(|n| (0..n).map(|_| bare()).sum())
    });

    let mut robot = Robot::start();
    let (q50, q99) = percentiles(paced(|| robot.round_trip()));
    eprintln!(
        "ros2/state_to_command at 50 Hz: median {q50:.3} ms, p99 {q99:.3} ms (500 round trips); \
         {:.1}x the bare DDS round trip at the median",
        q50 / p50
    );
    c.bench_function("ros2/state_to_command", |b| {
        b.iter_custom(|n| (0..n).map(|_| robot.round_trip()).sum())
    });
    drop(robot);
    stop.store(true, std::sync::atomic::Ordering::Relaxed);
    let _ = echo.join();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30).measurement_time(Duration::from_secs(5));
    targets = ros2
}
criterion_main!(benches);
