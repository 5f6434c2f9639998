# The stacking scene with a Universal Robots UR5e and a Robotiq 2F-85 instead of the Sawyer:
# robosuite's Stack with its UR5e and that arm's default gripper (robots/ur5e.urdf, generated from
# robosuite's MJCF by python/arbor/tools/mjcf_to_urdf.py: the gripper's 4-bar fingers as one
# prismatic joint each, docs/robots.md), on the same mount and at the same base as the Sawyer.
# Everything but the robot is scenes/stack.yaml.
kind: arm
scene: stack.yaml
robot:
  urdf: ../robots/ur5e.urdf
  base: [-0.56, 0.0, 0.912]
  arm_joints: [shoulder_pan_joint, shoulder_lift_joint, elbow_joint, wrist_1_joint, wrist_2_joint, wrist_3_joint]
  tool_frame: grip_point
  fingers: [finger_joint, right_outer_knuckle_joint]
  # robosuite's init_qpos [-0.470, -1.735, 2.480, -2.275, -1.590, -1.991] turned until the tool
  # points straight down (it leans 2.6 degrees) and its x lies along the world's y; the grip
  # point stays at (-0.226, -0.024, 0.982).
  q0: [-0.485165, -1.759142, 2.511218, -2.322872, -1.570796, -2.055961]
  q0_noise_rad: 0.02
  hand:
    open_gap_m: 0.0854              # the pads 85.4 mm apart open; each finger travels 42.25 mm
    closing_frame: gripper_base
    closing_axis: [0.0, 1.0, 0.0]
    finger_samples_m: [0.0427, 0.0585, 0.0742]   # each open finger spans 42.7–74.2 mm from the centre
    finger_half_width_m: 0.01
  osc:
    torque_limits: [150.0, 150.0, 150.0, 28.0, 28.0, 28.0]   # robosuite's actuator ranges (the URDF's)
