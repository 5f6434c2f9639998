# Seed 001's stacking scene: robosuite's Stack with a Sawyer (shared/reference/stack-robosuite.md).
# The red cubeA is picked and stacked on the green cubeB. Trees name this file from `world:`
# (`scene: ../scenes/stack.yaml`) and may override any field; docs/scenes.md is the reference.
kind: arm
robot:
  urdf: ../robots/sawyer.urdf
  base: [-0.56, 0.0, 0.912]
  base_rpy: [0.0, 0.0, 0.0]
  arm_joints: [right_j0, right_j1, right_j2, right_j3, right_j4, right_j5, right_j6]
  tool_frame: grip_point
  fingers: [l_finger_joint, r_finger_joint]
  q0: [0.0, -1.18, 0.0, 2.18, 0.0, 0.57, -1.57]
  q0_noise_rad: 0.02
  friction: 1.0
  hand:
    open_gap_m: 0.0596              # pads 59.6 mm apart open, 13.6 mm fully closed
    closing_frame: gripper_base     # the fingers close along this frame's y
    closing_axis: [0.0, 1.0, 0.0]
    finger_samples_m: [0.032, 0.039, 0.0455]   # each open finger spans 32–46 mm from the centre
    finger_half_width_m: 0.005
  osc:                              # robosuite's OSC_POSITION gains (control/osc.rs documents each)
    kp: 150.0
    damping_ratio: 1.0
    kp_orientation: 150.0
    kp_null: 10.0
    max_step_m: 0.05                # a full-scale command asks for 5 cm
    torque_limits: [80.0, 80.0, 40.0, 40.0, 9.0, 9.0, 9.0]   # the URDF's effort limits
    singularity_damping: 0.0
    max_yaw_rate: 1.5
    # The goal's box (robosuite's position_limits): 10 cm beyond the table's edges, from 10 cm
    # below its top (a grasp presses down through its goal; at the top itself the SAC pick picks
    # 899 of 1,000 instead of 921) to 60 cm above. A learned leaf that wanders stops at its walls.
    position_limits: [[-0.5, -0.5, 0.7], [0.5, 0.5, 1.4]]
  gripper: { squeeze_n: 10.0, kp_open: 2000.0, max_force_n: 20.0 }
tables:
  table: { centre: [0.0, 0.0], top_z: 0.8, half: [0.4, 0.4, 0.025], friction: 1.0 }
placement:
  range_m: 0.08                     # robosuite's ±0.08 m; seed 001 used ±0.15 m
  min_separation_m: 0.0637
  attempts: 1000
  drop_m: 0.01
objects:                            # placed in this order
  cubeB:
    shape: { box: [0.025, 0.025, 0.025] }
    mass_kg: 0.125
    friction: 1.0
    colour: [0.15, 0.65, 0.2]
  cubeA:
    shape: { box: [0.02, 0.02, 0.02] }
    mass_kg: 0.064
    friction: 1.0
    colour: [0.85, 0.15, 0.15]
focus: cubeA
goal:
  # cubeA (the tree's `source`) rests on cubeB (`target`), released, and still does 0.5 s later.
  condition:
    all:
      - on_top: { object: "{source}", on: "{target}" }
      - not: { holding: { object: "{source}" } }
  hold_s: 0.5
control_hz: 20
horizon: 1000
# 5 ms steps of 2 substeps (2.5 ms of integration; robosuite's MuJoCo steps 2 ms): 3.2x the
# control steps of 2 ms x 4, with every arm task's 1,000-episode rate kept (docs/performance.md).
sim: { dt_s: 0.005, gravity: [0.0, 0.0, -9.81], contact_frequency_hz: 300.0, contact_damping_ratio: 10.0, solver_iterations: 2 }
faults:                           # each off by default; docs/scenes.md#faults
  obs_noise_m: 0.0                # Gaussian noise on the object positions leaves and policies observe, m
  obs_noise_rad: 0.0              # ... and on their orientations, rad
  joint_noise_rad: 0.0            # encoder noise on the joints the controllers measure, rad
  latency_periods: 0              # objects observed this many control periods late
  drop_rate: 0.0                  # fraction of control periods whose command is lost
  torque_scale: 1.0               # every joint torque times this
  mass_scale: [1.0, 1.0]          # each object's mass times a factor drawn from this range per episode
  friction_scale: [1.0, 1.0]      # each object's friction times a factor drawn per episode
  seed: 0                         # mixed into the faults' own stream
