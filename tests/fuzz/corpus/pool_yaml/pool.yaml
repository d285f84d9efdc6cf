# The object pool: 34 light household-like objects (paper §4.1–4.2: "a pool of 34 objects", light,
# up to 50 g). Format (see README.md): sizes follow MuJoCo's geom convention — box: half extents;
# sphere: radius; cylinder/capsule: radius, half length; ellipsoid: semi-axes — in metres; pos in
# metres and euler in radians (fixed axes X, Y, Z) place a part in the object frame. `ring` makes a
# wall of box segments (radius to the wall's middle, thickness, height; tilt leans it outward).
# Every object fits between the KG-2's fingers (< 0.07 m wide) in at least one orientation.
objects:
  # --- boxes ---
  - {name: box_small,  mass: 0.015, friction: 0.8, rgba: [0.85, 0.30, 0.25, 1], parts: [{type: box, size: [0.020, 0.015, 0.015]}]}
  - {name: box_medium, mass: 0.030, friction: 0.8, rgba: [0.90, 0.60, 0.20, 1], parts: [{type: box, size: [0.030, 0.020, 0.020]}]}
  - {name: box_long,   mass: 0.025, friction: 0.8, rgba: [0.35, 0.65, 0.30, 1], parts: [{type: box, size: [0.050, 0.015, 0.015]}]}
  - {name: box_flat,   mass: 0.020, friction: 0.8, rgba: [0.30, 0.50, 0.85, 1], parts: [{type: box, size: [0.035, 0.025, 0.010]}]}
  - {name: cube_3cm,   mass: 0.012, friction: 0.8, rgba: [0.80, 0.25, 0.60, 1], parts: [{type: box, size: [0.015, 0.015, 0.015]}]}
  - {name: cube_5cm,   mass: 0.035, friction: 0.8, rgba: [0.95, 0.85, 0.25, 1], parts: [{type: box, size: [0.025, 0.025, 0.025]}]}
  # --- cylinders ---
  - {name: cylinder_thin,  mass: 0.015, friction: 0.8, rgba: [0.20, 0.70, 0.70, 1], parts: [{type: cylinder, size: [0.012, 0.040]}]}
  - {name: cylinder_can,   mass: 0.040, friction: 0.8, rgba: [0.75, 0.75, 0.80, 1], parts: [{type: cylinder, size: [0.025, 0.040]}]}
  - {name: cylinder_short, mass: 0.015, friction: 0.8, rgba: [0.55, 0.35, 0.75, 1], parts: [{type: cylinder, size: [0.020, 0.015]}]}
  - {name: cylinder_wide,  mass: 0.035, friction: 0.8, rgba: [0.95, 0.45, 0.45, 1], parts: [{type: cylinder, size: [0.030, 0.020]}]}
  # --- spheres ---
  - {name: sphere_small,  mass: 0.010, friction: 0.9, rgba: [0.95, 0.55, 0.10, 1], parts: [{type: sphere, size: [0.020]}]}
  - {name: sphere_medium, mass: 0.025, friction: 0.9, rgba: [0.40, 0.80, 0.40, 1], parts: [{type: sphere, size: [0.027]}]}
  - {name: ball_soft,     mass: 0.045, friction: 1.0, rgba: [0.85, 0.90, 0.30, 1], parts: [{type: sphere, size: [0.032]}]}
  # --- capsules ---
  - {name: capsule_short, mass: 0.015, friction: 0.8, rgba: [0.30, 0.30, 0.75, 1], parts: [{type: capsule, size: [0.015, 0.020]}]}
  - {name: capsule_long,  mass: 0.020, friction: 0.8, rgba: [0.70, 0.30, 0.30, 1], parts: [{type: capsule, size: [0.012, 0.045]}]}
  - {name: capsule_fat,   mass: 0.030, friction: 0.8, rgba: [0.30, 0.60, 0.50, 1], parts: [{type: capsule, size: [0.022, 0.020]}]}
  # --- ellipsoids ---
  - {name: egg,            mass: 0.025, friction: 0.8, rgba: [0.95, 0.92, 0.85, 1], parts: [{type: ellipsoid, size: [0.020, 0.020, 0.028]}]}
  - {name: ellipsoid_flat, mass: 0.020, friction: 0.8, rgba: [0.60, 0.45, 0.30, 1], parts: [{type: ellipsoid, size: [0.035, 0.025, 0.012]}]}
  - {name: ellipsoid_long, mass: 0.025, friction: 0.8, rgba: [0.45, 0.25, 0.55, 1], parts: [{type: ellipsoid, size: [0.050, 0.018, 0.018]}]}
  - {name: pen,            mass: 0.010, friction: 0.8, rgba: [0.10, 0.10, 0.60, 1], parts: [{type: capsule, size: [0.009, 0.060], euler: [0, 1.5707963, 0]}]}
  # --- non-convex: several convex parts ---
  - name: mug
    mass: 0.045
    friction: 0.8
    rgba: [0.90, 0.90, 0.95, 1]
    parts:
      - {type: ring, radius: 0.024, thickness: 0.004, height: 0.07, segments: 12, pos: [0, 0, 0]}
      - {type: cylinder, size: [0.026, 0.003], pos: [0, 0, -0.032]}
      - {type: capsule, size: [0.004, 0.018], pos: [0.040, 0, 0]}
      - {type: capsule, size: [0.004, 0.007], pos: [0.033, 0, 0.018], euler: [0, 1.5707963, 0]}
      - {type: capsule, size: [0.004, 0.007], pos: [0.033, 0, -0.018], euler: [0, 1.5707963, 0]}
  - name: bowl
    mass: 0.040
    friction: 0.8
    rgba: [0.85, 0.55, 0.35, 1]
    parts:
      - {type: cylinder, size: [0.020, 0.003], pos: [0, 0, -0.015]}
      - {type: ring, radius: 0.030, thickness: 0.004, height: 0.035, segments: 12, tilt: 0.5, pos: [0, 0, 0]}
  - name: tape_roll
    mass: 0.030
    friction: 0.9
    rgba: [0.80, 0.80, 0.70, 1]
    parts:
      - {type: ring, radius: 0.026, thickness: 0.010, height: 0.025, segments: 12}
  - name: L_block
    mass: 0.030
    friction: 0.8
    rgba: [0.90, 0.40, 0.15, 1]
    parts:
      - {type: box, size: [0.040, 0.012, 0.015], pos: [0, 0, 0]}
      - {type: box, size: [0.012, 0.025, 0.015], pos: [-0.028, 0.037, 0]}
  - name: T_block
    mass: 0.030
    friction: 0.8
    rgba: [0.20, 0.55, 0.90, 1]
    parts:
      - {type: box, size: [0.040, 0.012, 0.015], pos: [0, 0, 0]}
      - {type: box, size: [0.012, 0.025, 0.015], pos: [0, 0.037, 0]}
  - name: U_block
    mass: 0.035
    friction: 0.8
    rgba: [0.55, 0.80, 0.20, 1]
    parts:
      - {type: box, size: [0.040, 0.010, 0.015], pos: [0, 0, 0]}
      - {type: box, size: [0.010, 0.022, 0.015], pos: [-0.030, 0.032, 0]}
      - {type: box, size: [0.010, 0.022, 0.015], pos: [0.030, 0.032, 0]}
  - name: Z_block
    mass: 0.035
    friction: 0.8
    rgba: [0.75, 0.20, 0.35, 1]
    parts:
      - {type: box, size: [0.012, 0.035, 0.015], pos: [0, 0, 0]}
      - {type: box, size: [0.022, 0.012, 0.015], pos: [0.034, 0.023, 0]}
      - {type: box, size: [0.022, 0.012, 0.015], pos: [-0.034, -0.023, 0]}
  - name: cross
    mass: 0.030
    friction: 0.8
    rgba: [0.95, 0.75, 0.10, 1]
    parts:
      - {type: box, size: [0.045, 0.011, 0.012]}
      - {type: box, size: [0.011, 0.045, 0.012]}
  - name: corner_block
    mass: 0.040
    friction: 0.8
    rgba: [0.35, 0.35, 0.40, 1]
    parts:
      - {type: box, size: [0.030, 0.030, 0.008], pos: [0, 0, -0.022]}
      - {type: box, size: [0.030, 0.008, 0.022], pos: [0, -0.022, 0.008]}
      - {type: box, size: [0.008, 0.022, 0.022], pos: [-0.022, 0.008, 0.008]}
  - name: dumbbell
    mass: 0.045
    friction: 0.8
    rgba: [0.25, 0.25, 0.25, 1]
    parts:
      - {type: capsule, size: [0.008, 0.035], euler: [0, 1.5707963, 0]}
      - {type: sphere, size: [0.020], pos: [-0.045, 0, 0]}
      - {type: sphere, size: [0.020], pos: [0.045, 0, 0]}
  - name: hammer_toy
    mass: 0.035
    friction: 0.8
    rgba: [0.70, 0.50, 0.25, 1]
    parts:
      - {type: capsule, size: [0.008, 0.050], euler: [0, 1.5707963, 0]}
      - {type: box, size: [0.012, 0.030, 0.014], pos: [0.060, 0, 0]}
  - name: bottle
    mass: 0.040
    friction: 0.8
    rgba: [0.30, 0.75, 0.85, 0.9]
    parts:
      - {type: cylinder, size: [0.024, 0.040], pos: [0, 0, -0.015]}
      - {type: cylinder, size: [0.011, 0.020], pos: [0, 0, 0.040]}
  - name: spool
    mass: 0.025
    friction: 0.8
    rgba: [0.85, 0.70, 0.55, 1]
    parts:
      - {type: cylinder, size: [0.012, 0.025]}
      - {type: cylinder, size: [0.026, 0.003], pos: [0, 0, 0.025]}
      - {type: cylinder, size: [0.026, 0.003], pos: [0, 0, -0.025]}
  - name: mushroom
    mass: 0.030
    friction: 0.8
    rgba: [0.80, 0.25, 0.20, 1]
    parts:
      - {type: cylinder, size: [0.010, 0.020], pos: [0, 0, -0.010]}
      - {type: ellipsoid, size: [0.030, 0.030, 0.015], pos: [0, 0, 0.012]}
