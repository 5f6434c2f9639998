# A cube into a bin: the stacking scene's cubeA alone on the table, and a bin built from boxes
# (a floor and four walls, 12 × 12 cm inside, 5 cm high) beside the table centre.
kind: arm
scene: stack.yaml
objects:
  cubeB: ~                          # the stacking scene's second cube is not here
fixtures:
  bin:
    bin: { centre: [0.0, 0.22], inner_half: [0.06, 0.06], height: 0.05, wall: 0.01, floor: 0.01 }
goal:
  # The tree's `source` inside the bin (its region is the bin's inside), released, 0.5 s on.
  condition:
    all:
      - in_region: { object: "{source}", region: "{target}" }
      - not: { holding: { object: "{source}" } }
  hold_s: 0.5
