# Three cubes for a tower: the stacking scene with a blue cubeC beside cubeA and cubeB. The
# tower is built bottom up: cubeA onto cubeB, then cubeC onto cubeA.
kind: arm
scene: stack.yaml
objects:
  cubeC:
    shape: { box: [0.02, 0.02, 0.02] }
    mass_kg: 0.064
    colour: [0.15, 0.3, 0.85]
placement: { range_m: 0.1 }
goal:
  condition:
    all:
      - on_top: { object: "{middle}", on: "{base}" }
      - on_top: { object: "{top}", on: "{middle}" }
      - not: { holding: { object: "{top}" } }
  hold_s: 0.5
--world
objects.cubeC=~
