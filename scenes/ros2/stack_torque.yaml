# The stacking scene over ROS 2 at the torque level (docs/ros2.md): the served robot takes the
# arm's joint torques each physics step, as a ros2_control effort controller does
# (std_msgs/Float64MultiArray), and publishes its joint states at that rate; arbor's OSC, in the
# controller, computes them from each joint state. The gripper stays the robot's: one command a
# control period.
kind: arm
scene: stack.yaml
outside:
  world: a ROS 2 arm (Sawyer), effort-controlled
  command:
    level: torque
    action: [zero, zero, zero, zero, zero, zero, zero, grip]   # the torques go on their own topic
    grip: { close: 1.0, open: -1.0 }
ros2:
  command: /arbor/effort
