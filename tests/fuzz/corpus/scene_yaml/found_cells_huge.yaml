name: x
rig: rig_fig13.yaml
pool: ../models/objects/pool.yaml
background:
  type: pillars
  cells: [4, 444444444444444444444444444444444444444444444444444444444444444444444444444]
