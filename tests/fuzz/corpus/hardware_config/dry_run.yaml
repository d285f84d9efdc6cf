# A dry run against the stand-in nodes (hardware/README.md, "Testing without a robot"): the steps
# set-up with the blocks of seed 1000, one camera whose true pose the fake camera wrote.
scene: ../../scenes/steps.yaml
background_seed: 1000
driver: /m1n6s200_driver
cameras:
  - name: camera1
    depth_topic: /camera/depth/image_rect_raw
    info_topic: /camera/depth/camera_info
    calibration: camera1.json
