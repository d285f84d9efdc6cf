name: x
rig: rig_fig13.yaml
pool: ../models/objects/pool.yaml
field: 0.3
background: {type: steps}
