//! The command on the wire, both ends, by the scene's command level (a joint trajectory, a
//! twist with a gripper command, joint torques): the controller's publishers and its hold, and
//! what a served robot hears: the subscriptions, and a period's command taken from them.

use std::time::Duration;

use crate::ros2::msg::{
    Float64MultiArray, Header, JointState, JointTrajectory, JointTrajectoryPoint, Time, Twist,
    TwistStamped,
};
use crate::ros2::{Node, Publisher, Ros2Error, Ros2Settings, Subscription};

/// The command a served robot executes each period.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Drive {
    /// A joint reference (`trajectory_msgs/JointTrajectory`, one point).
    JointReference,
    /// A task-space twist over the period (`geometry_msgs/TwistStamped`, base frame) and a
    /// gripper command (`std_msgs/Float64MultiArray`, one value: > 0 closes).
    Twist,
    /// The arm's joint torques each physics step (`std_msgs/Float64MultiArray`, as a
    /// `ros2_control` effort controller takes them) and the gripper command: the joint state
    /// is published at every physics step.
    Effort,
}

/// The command's subscriptions.
pub(super) enum Command {
    /// `joint_reference`: a one-point trajectory a period.
    Trajectory(Subscription<JointTrajectory>),
    /// `task_space`: a twist a period and the gripper's command.
    Twist {
        twist: Subscription<TwistStamped>,
        gripper: Subscription<Float64MultiArray>,
        /// The gripper's last command (open until one comes).
        grip: f64,
    },
    /// `torque`: the joint torques each physics step (taken by the serve loop) and the
    /// gripper's command.
    Effort {
        effort: Subscription<Float64MultiArray>,
        gripper: Subscription<Float64MultiArray>,
        /// The gripper's last command.
        grip: f64,
    },
}

/// One period's command, as received.
pub(super) enum Received {
    /// The period's joint reference.
    Trajectory(JointTrajectory),
    /// The period's twist and the gripper's latest command.
    Twist(TwistStamped, f64),
}

impl Command {
    /// The subscriptions of the command `drive`, on the topics of `settings`.
    pub fn open(node: &mut Node, settings: &Ros2Settings, drive: Drive) -> Result<Self, Ros2Error> {
        Ok(match drive {
            Drive::JointReference => Command::Trajectory(node.subscription(&settings.command)?),
            Drive::Twist => Command::Twist {
                twist: node.subscription(&settings.command)?,
                gripper: node.subscription(&settings.gripper)?,
                grip: -1.0,
            },
            Drive::Effort => Command::Effort {
                effort: node.subscription(&settings.command)?,
                gripper: node.subscription(&settings.gripper)?,
                grip: -1.0,
            },
        })
    }

    /// The gripper's latest command (kept from the last period if none came).
    pub fn latest_grip(&mut self) -> Result<f64, Ros2Error> {
        match self {
            Command::Trajectory(_) => Ok(-1.0),
            Command::Twist { gripper, grip, .. } | Command::Effort { gripper, grip, .. } => {
                latest(gripper, grip)
            }
        }
    }

    /// The next command stamped `stamp` (or zero: a hold), waiting up to `wait`.
    pub fn wait(&mut self, stamp: Time, wait: Duration) -> Result<Option<Received>, Ros2Error> {
        let fits = |t: Time| t == stamp || t == Time::default();
        match self {
            Command::Trajectory(s) => Ok(s
                .wait(wait)?
                .filter(|c| fits(c.header.stamp))
                .map(Received::Trajectory)),
            Command::Effort { .. } => Ok(None),
            Command::Twist {
                twist,
                gripper,
                grip,
            } => {
                let Some(t) = twist.wait(wait)?.filter(|c| fits(c.header.stamp)) else {
                    return Ok(None);
                };
                // The gripper's command is published before the twist: the latest one holds.
                Ok(Some(Received::Twist(t, latest(gripper, grip)?)))
            }
        }
    }

    pub fn drain(&mut self) -> Result<(), Ros2Error> {
        match self {
            Command::Trajectory(s) => while s.take()?.is_some() {},
            Command::Effort {
                effort,
                gripper,
                grip,
            } => {
                while effort.take()?.is_some() {}
                while gripper.take()?.is_some() {}
                *grip = -1.0;
            }
            Command::Twist {
                twist,
                gripper,
                grip,
            } => {
                while twist.take()?.is_some() {}
                while gripper.take()?.is_some() {}
                *grip = -1.0;
            }
        }
        Ok(())
    }
}

/// The joint positions and velocities of a trajectory's first point in the model's joint
/// order (`names`); `None` if it lacks a joint or its lengths disagree.
pub(super) fn joint_reference(
    c: &JointTrajectory,
    names: &[String],
) -> Option<(Vec<f64>, Vec<f64>)> {
    let point = c.points.first()?;
    let n = c.joint_names.len();
    if point.positions.len() != n || (point.velocities.len() != n && !point.velocities.is_empty()) {
        return None;
    }
    let mut q = Vec::with_capacity(names.len());
    let mut qd = Vec::with_capacity(names.len());
    for name in names {
        let i = c.joint_names.iter().position(|j| j == name)?;
        q.push(point.positions[i]);
        qd.push(point.velocities.get(i).copied().unwrap_or(0.0));
    }
    Some((q, qd))
}

/// The gripper's latest command on `gripper`, else `grip` kept.
fn latest(gripper: &mut Subscription<Float64MultiArray>, grip: &mut f64) -> Result<f64, Ros2Error> {
    while let Some(g) = gripper.take()? {
        if let Some(&v) = g.data.first() {
            *grip = v;
        }
    }
    Ok(*grip)
}

/// The command's publishers, by the scene's command level.
pub(super) enum CommandOut {
    /// `joint_reference`: a one-point `JointTrajectory`.
    Trajectory(Publisher<JointTrajectory>),
    /// `torque`: the arm's joint torques each physics step and the gripper's command.
    Effort {
        effort: Publisher<Float64MultiArray>,
        gripper: Publisher<Float64MultiArray>,
        grip: f64,
    },
    /// `task_space`: the period's twist (base frame) and the gripper's command.
    Twist {
        twist: Publisher<TwistStamped>,
        gripper: Publisher<Float64MultiArray>,
        /// The gripper's last command, which a hold keeps.
        grip: f64,
    },
}

impl CommandOut {
    /// The topics the robot must subscribe to before it is commanded.
    pub fn topics(&self) -> Vec<&str> {
        match self {
            CommandOut::Trajectory(p) => vec![p.topic()],
            CommandOut::Twist { twist, gripper, .. } => vec![twist.topic(), gripper.topic()],
            CommandOut::Effort {
                effort, gripper, ..
            } => vec![effort.topic(), gripper.topic()],
        }
    }

    /// Commands the robot to hold where `state` saw it (the joints `joints`, else all it
    /// names), at rest, stamped zero: an answer to whatever state the robot is in; the gripper
    /// keeps its last command.
    pub fn hold(
        &self,
        state: &JointState,
        joints: Option<&[String]>,
        dt: f64,
    ) -> Result<(), Ros2Error> {
        let header = Header::default();
        match self {
            CommandOut::Trajectory(p) => {
                let names = joints.map_or_else(|| state.name.clone(), <[String]>::to_vec);
                let order: Vec<usize> = (names.iter())
                    .filter_map(|n| state.name.iter().position(|s| s == n))
                    .collect();
                let q: Vec<f64> = order.iter().map(|&i| state.position[i]).collect();
                let rest = vec![0.0; q.len()];
                p.publish(trajectory(header, names, &q, &rest, dt))
            }
            CommandOut::Twist {
                twist,
                gripper,
                grip,
            } => {
                gripper.publish(grip_command(*grip))?;
                twist.publish(TwistStamped {
                    header,
                    twist: Twist::default(),
                })
            }
            // No torque holds an arm without its next joint state: an empty command leaves
            // it to its driver's hold (arbor's served arm: gravity compensation).
            CommandOut::Effort {
                effort,
                gripper,
                grip,
            } => {
                gripper.publish(grip_command(*grip))?;
                effort.publish(Float64MultiArray::default())
            }
        }
    }
}

/// The gripper's command: one value, −1 open to 1 closed.
pub(super) fn grip_command(grip: f64) -> Float64MultiArray {
    Float64MultiArray {
        data: vec![grip],
        ..Default::default()
    }
}

/// A one-point trajectory: the joints at `q`, moving at `qd`, one period `dt` on.
pub(super) fn trajectory(
    header: Header,
    names: Vec<String>,
    q: &[f64],
    qd: &[f64],
    dt: f64,
) -> JointTrajectory {
    JointTrajectory {
        header,
        joint_names: names,
        points: vec![JointTrajectoryPoint {
            positions: q.to_vec(),
            velocities: qd.to_vec(),
            accelerations: Vec::new(),
            effort: Vec::new(),
            time_from_start: crate::ros2::msg::Duration::from_secs(dt),
        }],
    }
}
