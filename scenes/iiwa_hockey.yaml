# The Air Hockey Challenge's 7-DoF task: its KUKA LBR iiwa14 with the 0.585 m rod and the mallet
# on a universal joint, at robot 1's base, under the challenge's control interface (a joint
# position and velocity every 20 ms, cubic interpolation, PD with the model's feed-forward at
# 1 ms, the challenge's gains). The table, puck, rims and tasks are those of scenes/hockey.yaml;
# the facts (with the challenge's file and line) are in docs/hockey.md#the-7-dof-iiwa14.
kind: hockey
task: hit                         # hit | defend | prepare | play
serves: 5
robot: ../robots/iiwa14_hockey.urdf
robot_base: [-1.51, 0.0, -0.1]
# The challenge's start (env_single.py _compute_init_state): the universal joint at (0.65, 0,
# 0.1645) in the robot frame, i.e. (-0.86, 0) on the table, 0.0645 above it.
q0: [0.0, -0.1960673452, 0.0, -1.8436389809, 0.0, 0.9704222379, 0.0]
mallet_frame: mallet              # the universal joint's centre: the challenge's end effector
spatial:                          # what the planar arm holds by construction, and the challenge counts for the 7-DoF
  height_m: 0.0645                # the mallet frame over the table (the challenge's 0.1645 in the robot frame)
  height_tolerance_m: 0.02        # its ee constraint: 0.1645 ± 0.02
  links: [link_4, link_7]         # its link constraint: the elbow and the wrist...
  link_height_m: 0.15             # ...above 0.25 in the robot frame
mallet_radius: 0.04815
mallet_restitution: 0.43
control_hz: 50
horizon: 500
sim: { dt_s: 0.001, gravity: [0.0, 0.0, -9.81], contact_frequency_hz: 300.0, contact_damping_ratio: 10.0, solver_iterations: 4 }
pd:                               # PositionControlIIWA's gains (position_control_wrapper.py)
  kp: [1500.0, 1500.0, 1200.0, 1200.0, 1000.0, 1000.0, 500.0]
  kd: [60.0, 80.0, 60.0, 30.0, 10.0, 1.0, 0.5]
  # env_info's joint_acc_limit, 10 x the velocity limits (the challenge never enforces it)
  acceleration_limits: [14.8353, 14.8353, 17.4533, 13.0900, 22.6893, 23.5619, 23.5619]
  limit_fraction: 0.9
  rejoin_rad_s: 60.0
  velocity_filter: 0.274          # the challenge filters the measured velocity its PD and observation use (env_single.py)
safety:
  filter: true
  margin_m: 0.01
