# Five cubes for a tower: the tower-of-four scene with a purple cubeE. Built bottom up: cubeA
# onto cubeB, cubeC onto cubeA, cubeD onto cubeC, cubeE onto cubeD (trees/tower5.yaml); placed
# as tower4's, 10 cm apart, in ±0.15 m (five do not always fit in ±0.12 m).
kind: arm
scene: tower4.yaml
placement: { range_m: 0.15, min_separation_m: 0.10 }
objects:
  cubeE:
    shape: { box: [0.02, 0.02, 0.02] }
    mass_kg: 0.064
    colour: [0.6, 0.2, 0.75]
goal:
  condition:
    all:
      - on_top: { object: "{middle}", on: "{base}" }
      - on_top: { object: "{top}", on: "{middle}" }
      - on_top: { object: "{crown}", on: "{top}" }
      - on_top: { object: "{spire}", on: "{crown}" }
      - not: { holding: { object: "{spire}" } }
  hold_s: 0.5
