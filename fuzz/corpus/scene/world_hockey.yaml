# Seed 002's air-hockey scene: the Air Hockey Challenge's 3-DoF task (shared/reference/air-hockey.md).
# World frame = table frame (centre of the playing area, x toward the opponent). The referee
# (hit: into the opponent's goal; defend: stopped in the own half; play: several serves) and
# the challenge's constraint accounting are the `task:`'s. docs/scenes.md is the reference.
kind: hockey
task: hit                         # hit | defend | play
serves: 5                         # pucks served in a play episode
robot: ../robots/planar_3dof.urdf
robot_base: [-1.51, 0.0, -0.1]
q0: [-1.1557, 1.3002, 1.4428]     # the mallet at (-0.86, 0)
mallet_frame: mallet
mallet_radius: 0.04815
table_size: [1.948, 1.038]
goal_width: 0.25
rim_thickness: 0.045
puck_radius: 0.03165
puck_mass: 0.01
puck_damping: [0.2125, 0.2562, 0.4]   # decay of x, y and spin velocity, 1/s
rim_restitution: 0.79
mallet_restitution: 0.43
control_hz: 50
horizon: 500                      # control periods (per serve in play)
sim: { dt_s: 0.001, gravity: [0.0, 0.0, -9.81], contact_frequency_hz: 300.0, contact_damping_ratio: 10.0, solver_iterations: 4 }
pd:                               # the challenge's joint PD, cubic interpolation and limiter
  kp: [960.0, 480.0, 240.0]
  kd: [60.0, 20.0, 4.0]
  acceleration_limits: [6.283185307179586, 6.283185307179586, 8.377580409572781]   # 2π, 2π, 8π/3 rad/s²
  limit_fraction: 0.9
  rejoin_rad_s: 60.0
safety:                           # the filter below every leaf: the mallet's reference stays this far inside the table bound
  filter: true
  margin_m: 0.01
hit_x: [-0.7, -0.2]               # hit start: puck x range and largest |y|, m
hit_y: 0.39105
defend_x: [0.29, 0.65]            # defend start: x range, largest |y|, speed range, heading, spin
defend_y: 0.4
defend_speed: [1.0, 3.0]
defend_heading: 0.5
defend_spin: 10.0
faults:                           # each off by default; docs/scenes.md#faults
  obs_noise_m: 0.0                # Gaussian noise on the puck position leaves and policies observe, m
  joint_noise_rad: 0.0            # encoder noise on the joints the controllers measure, rad
  latency_periods: 0              # the puck observed this many control periods late
  drop_rate: 0.0                  # fraction of control periods whose command is lost
  torque_scale: 1.0               # every joint torque times this
  mass_scale: [1.0, 1.0]          # the puck mass times a factor drawn from this range per episode
  puck_speed_noise: 0.0           # a served puck's speed times 1 + this × N(0, 1)
  seed: 0                         # mixed into the faults' own stream
--world
serves=5
puck_radius=0.04
