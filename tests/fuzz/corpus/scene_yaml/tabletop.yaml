# Paper Fig. 12 (c) "table top": objects on the plain table, no blocks.
name: tabletop
rig: rig_fig13.yaml
pool: ../models/objects/pool.yaml
objects_per_round: 10          # §4.2
field:
  size: [0.30, 0.30]
background:
  type: tabletop
