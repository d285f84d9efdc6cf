# Paper Fig. 12 (a) "steps": wooden blocks lying horizontally, stacked to random heights, under and
# around the objects. Each grid cell of the field holds 0..3 planks.
name: steps
rig: rig_fig13.yaml
pool: ../models/objects/pool.yaml
objects_per_round: 10          # "10 objects were randomly selected from a pool of 34" (§4.2)
field:
  size: [0.30, 0.30]
background:
  type: steps
  cells: [3, 3]
  block: [0.095, 0.095, 0.025] # one plank: footprint x, y and thickness (m)
  min_layers: 0
  max_layers: 3
