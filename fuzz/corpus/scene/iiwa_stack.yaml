# The stacking scene with a KUKA LBR iiwa 7 and the Panda's gripper instead of the Sawyer:
# robosuite's Stack with its IIWA (robots/iiwa.urdf, generated from robosuite's MJCF by
# python/arbor/tools/mjcf_to_urdf.py) and robosuite's PandaGripper (the IIWA's default, the
# Robotiq 2F-140, is refused by the converter: docs/robots.md), on the same mount and at the same
# base as the Sawyer. Everything but the robot is scenes/stack.yaml.
kind: arm
scene: stack.yaml
robot:
  urdf: ../robots/iiwa.urdf
  base: [-0.56, 0.0, 0.912]
  arm_joints: [joint_1, joint_2, joint_3, joint_4, joint_5, joint_6, joint_7]
  tool_frame: grip_point
  fingers: [finger_joint1, finger_joint2]
  # robosuite's init_qpos [0, 0.65, 0, -1.89, 0, 0.6, 0] turned until the tool points straight
  # down (it leans 0.09 degrees); the grip point stays at (-0.091, 0, 1.019).
  q0: [0.0, 0.650526, 0.0, -1.88891, 0.0, 0.602157, 0.0]
  q0_noise_rad: 0.02
  hand:                             # the Panda's gripper: scenes/panda_stack.yaml's hand
    open_gap_m: 0.079               # the pads 79 mm apart open; each finger travels 40 mm
    closing_frame: gripper_base
    closing_axis: [0.0, 1.0, 0.0]
    finger_samples_m: [0.0395, 0.053, 0.0664]   # each open finger spans 39.5–66.4 mm from the centre
    finger_half_width_m: 0.0105
  osc:
    torque_limits: [176.0, 176.0, 110.0, 110.0, 110.0, 40.0, 40.0]   # robosuite's actuator ranges (the URDF's)
