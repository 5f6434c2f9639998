# seed 001's stacking scene with its Sawyer, reached over ROS 2 (docs/ros2.md). Both ends read this
# file: `run-tree serve scenes/ros2/stack.yaml --ros2` serves arbor's own world (the base scene) as
# a task-space robot driver, and `run-tree TREE --ros2 scenes/ros2/stack.yaml` controls whatever
# robot answers on these topics.
kind: arm
scene: ../stack.yaml
# The served robot's OSC at the gains trees/stack.yaml runs arbor's world with (its `world:`):
# the controller sends displacements, the robot's own controller tracks them.
robot: { osc: { kp: 1500, kp_orientation: 1500 } }
outside:
  world: a ROS 2 arm (Sawyer)
  quaternion: xyzw                      # geometry_msgs/Quaternion is scalar-last
  observation:
    # The controller's observation keys, made from the messages: the arm's joints in
    # `ros2.joints`' order, the fingers in `ros2.fingers`', each tf child frame's pose.
    joints: { position: joint_states.position, velocity: joint_states.velocity }
    # The URDF's finger joints: 0 open, positive closing.
    fingers: { position: fingers.position, velocity: fingers.velocity, open: [0.0, 0.0], closing: [1.0, 1.0] }
    objects:
      cubeA: { position: tf.cubeA.position, orientation: tf.cubeA.orientation }
      cubeB: { position: tf.cubeB.position, orientation: tf.cubeB.orientation }
  command:
    # Each period: the grip point's displacement and the tool's turn, sent as a
    # geometry_msgs/TwistStamped over the period (base frame), and the gripper's command.
    level: task_space
    action: [dx, dy, dz, rx, ry, rz, grip]
    max_step_m: 0.05                    # the base scene's robot.osc.max_step_m: a step is a step
    max_rotation_rad: 1.0               # a turn of up to 1 rad a period
    grip: { close: 1.0, open: -1.0 }
ros2:
  joint_states: /joint_states
  tf: /tf
  clock: /clock
  command: /arbor/twist
  gripper: /arbor/gripper
  episode: /arbor/episode
  verdict: /arbor/verdict
  tree_state: /arbor/tree_state
  world_frame: world
  joints: [right_j0, right_j1, right_j2, right_j3, right_j4, right_j5, right_j6]
  fingers: [l_finger_joint, r_finger_joint]
  timeout_s: 1.0
