# The planar air-hockey table reached over ROS 2 (docs/ros2.md). Both ends read this file:
# `run-tree serve scenes/ros2/hockey.yaml --ros2` serves arbor's own table (the base scene) as a
# robot driver, and `run-tree TREE --ros2 scenes/ros2/hockey.yaml` controls whatever robot answers
# on these topics: that server, or a real table's driver with the same topics and frames.
kind: hockey
scene: ../hockey.yaml
outside:
  world: a ROS 2 air-hockey table
  # The poses on /tf are in the table's frame (centre of the playing area, x toward the opponent).
  frame_origin: [0.0, 0.0]
  observation:
    # The controller's observation keys, made from the messages: the joint state in `ros2.joints`'
    # order, each tf child frame's position, and its velocity from its last two poses.
    puck_position: { key: tf.puck.position, index: [0, 1] }
    puck_velocity: { key: tf.puck.velocity, index: [0, 1] }
    joint_positions: { key: joint_states.position, index: [0, 1, 2] }
    joint_velocities: { key: joint_states.velocity, index: [0, 1, 2] }
  # A one-point trajectory_msgs/JointTrajectory each 20 ms: the joints' positions and velocities
  # at the end of the coming period, which the robot interpolates (cubic) and tracks (PD).
  command: { level: joint_reference }
ros2:
  # ROS 2's defaults where a stock system has them; arbor's own episode protocol under /arbor.
  joint_states: /joint_states
  tf: /tf
  clock: /clock
  command: /arbor/joint_trajectory
  episode: /arbor/episode
  verdict: /arbor/verdict
  tree_state: /arbor/tree_state
  world_frame: table
  joints: [planar_robot_1/joint_1, planar_robot_1/joint_2, planar_robot_1/joint_3]
  qos: { reliability: reliable, depth: 10 }
  timeout_s: 1.0
