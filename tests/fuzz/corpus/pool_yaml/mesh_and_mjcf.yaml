objects:
  - {name: tetra, mass: 0.02, friction: 0.8, rgba: [0.5, 0.5, 0.5, 1], mesh: tetra.obj, scale: 1.0}
  - {name: peg, mass: 0.02, mjcf: peg.xml}
  - name: ring_bowl
    mass: 0.03
    friction: 0.8
    parts:
      - {type: ring, radius: 0.03, thickness: 0.004, height: 0.03, segments: 8, tilt: 0.3}
      - {type: cylinder, size: [0.03, 0.003], pos: [0, 0, -0.015], euler: [0, 0, 0]}
