//! The messages a fake planar hockey robot sends over ROS 2 (its joint state, the puck's pose on
//! `/tf`), shared by the ROS 2 tests and the ROS 2 latency bench (`#[path]` there).

use arbor::ros2::msg::{Header, JointState, TfMessage, Time, TransformStamped};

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
