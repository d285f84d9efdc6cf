objects:
  - {folder: ., mass: 0.02, scale: 1.0}
  - {name: peg2, mjcf: peg.xml}
