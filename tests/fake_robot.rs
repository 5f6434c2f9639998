//! The messages a fake planar hockey robot sends over ROS 2 (its joint state, the puck's pose on
//! `/tf`), shared by the ROS 2 tests and the ROS 2 latency bench (`#[path]` there).

use std::time::{Duration, Instant};

use arbor::ros2::msg::{Header, JointState, JointTrajectory, TfMessage, Time, TransformStamped};
use arbor::ros2::{Publisher, Subscription};

/// The planar arm's start pose (rad): the mallet at home.
pub const HOME: [f64; 3] = [-1.1557, 1.3002, 1.4428];

/// A joint state of the planar arm at rest at home, stamped `t` (s), as its driver would send.
pub fn planar_state(t: f64) -> JointState {
    JointState {
        header: Header {
            stamp: Time::from_secs(t),
            frame_id: String::new(),
        },
        name: (1..=3)
            .map(|i| format!("planar_robot_1/joint_{i}"))
            .collect(),
        position: HOME.to_vec(),
        velocity: vec![0.0; 3],
        effort: Vec::new(),
    }
}

/// The puck at `(x, y)` (m) in the table's frame, stamped `t` (s), as one `/tf` message.
pub fn puck_at(t: f64, x: f64, y: f64) -> TfMessage {
    let mut tr = TransformStamped::default();
    tr.header.stamp = Time::from_secs(t);
    tr.header.frame_id = "table".into();
    tr.child_frame_id = "puck".into();
    tr.transform.translation.x = x;
    tr.transform.translation.y = y;
    TfMessage {
        transforms: vec![tr],
    }
}

/// Publishes the puck at `(x, y)` and the arm's state at t = 0 until a command stamped 0 answers
/// them, and returns it: the first may go out before the controller's reader has matched these
/// writers (volatile samples before that reach nobody), as a served robot answers each resent
/// reset.
pub fn first_answer(
    states: &Publisher<JointState>,
    tf: &Publisher<TfMessage>,
    commands: &mut Subscription<JointTrajectory>,
    (x, y): (f64, f64),
) -> JointTrajectory {
    let start = Instant::now();
    while start.elapsed() < Duration::from_secs(30) {
        tf.publish(puck_at(0.0, x, y)).unwrap();
        states.publish(planar_state(0.0)).unwrap();
        let until = Instant::now() + Duration::from_millis(200);
        while let Some(c) = commands
            .wait(until.saturating_duration_since(Instant::now()))
            .unwrap()
        {
            if c.header.stamp == Time::default() {
                return c;
            }
        }
    }
    panic!("no command answered the first state in 30 s");
}
