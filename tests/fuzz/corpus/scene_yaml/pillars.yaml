# Paper Fig. 12 (b) "pillars": the same wooden blocks standing vertically at random heights.
name: pillars
rig: rig_fig13.yaml
pool: ../models/objects/pool.yaml
objects_per_round: 10          # §4.2
field:
  size: [0.30, 0.30]
background:
  type: pillars
  cells: [4, 4]
  block: [0.045, 0.045, 0.025] # pillar cross-section x, y (m); z unused
  min_height: 0.04
  max_height: 0.12
  empty_probability: 0.25
