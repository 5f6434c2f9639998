# A can set upright on a coaster: a standing cylinder (5 cm across, 7 cm tall, 150 g) and an
# 8 × 8 × 1 cm coaster on the table, picked and placed by the UR5e with its Robotiq 2F-85
# (scenes/ur5e_stack.yaml). The Sawyer's 7 mm pads let a round can slide along them while the
# hand carries it (docs/results.md: 97.1 %); the 2F-85's 20 mm pads hold it.
kind: arm
scene: ur5e_stack.yaml
placement:
  # The coaster reaches 5.7 cm from its centre at a turn, the can 2.5 cm: drawn closer, the can
  # could start on the coaster's edge and tip over.
  min_separation_m: 0.09
objects:
  cubeB: ~
  cubeA: ~
  coaster:
    shape: { box: [0.04, 0.04, 0.005] }
    mass_kg: 0.03
    colour: [0.3, 0.3, 0.8]
  can:
    shape: { cylinder: [0.025, 0.035] }
    mass_kg: 0.15
    colour: [0.8, 0.8, 0.8]
focus: can
goal:
  # The tree's `source` on `target`, standing within 0.1 rad of the vertical, released, 0.5 s on.
  condition:
    all:
      - on_top: { object: "{source}", on: "{target}" }
      - upright: { object: "{source}", tolerance_rad: 0.1 }
      - not: { holding: { object: "{source}" } }
  hold_s: 0.5
