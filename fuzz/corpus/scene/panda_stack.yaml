# The stacking scene with a Franka Emika Panda instead of the Sawyer: robosuite's Stack with its
# Panda (robots/panda.urdf, generated from robosuite's MJCF by python/arbor/tools/mjcf_to_urdf.py), on the
# same mount and at the same base as the Sawyer. Everything but the robot is scenes/stack.yaml.
kind: arm
scene: stack.yaml
robot:
  urdf: ../robots/panda.urdf
  base: [-0.56, 0.0, 0.912]
  arm_joints: [joint1, joint2, joint3, joint4, joint5, joint6, joint7]
  tool_frame: grip_point
  fingers: [finger_joint1, finger_joint2]
  q0: [0.0, 0.19635, 0.0, -2.61799, 0.0, 2.94159, 0.785398]   # robosuite's init_qpos
  q0_noise_rad: 0.02
  hand:
    open_gap_m: 0.079               # the pads 79 mm apart open; each finger travels 40 mm
    closing_frame: gripper_base
    closing_axis: [0.0, 1.0, 0.0]
    finger_samples_m: [0.0395, 0.053, 0.0664]   # each open finger spans 39.5–66.4 mm from the centre
    finger_half_width_m: 0.0105
  osc:
    torque_limits: [80.0, 80.0, 80.0, 80.0, 80.0, 12.0, 12.0]   # robosuite's actuator ranges (the URDF's)
