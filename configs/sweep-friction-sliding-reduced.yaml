# A diagnosis of the Table 4 friction trend on the 2,000-particle model: the wall-friction
# variants with the spheres' rotation locked, so that every contact slides instead of rolling.
# With free rotation (and rolling resistance 0.1) the spheres roll on the slip surface and the
# wall friction hardly acts (configs/sweep-table4-reduced.yaml); the paper's strong friction
# trend (4547 m at 0.1 down to 3634 m at 0.4) is that of a sliding mass. Run with:
#   rockslide sweep configs/sweep-friction-sliding-reduced.yaml
sweep:
  base_config: reduced.yaml
  run_prefix: sliding-reduced
  set: {simulate.lock_rotation: true}
  runout_field: path_runout_m
  fall_height_field: path_fall_height_m
  field_runout_m: 4170
  field_fall_height_m: 1360
  groups:
    - parameter: wall friction (rotation locked)
      key: simulate.wall_friction
      unit: "1"
      trend: decreasing
      variants:
        - {value: 0.1, paper_runout_m: 4547, paper_fall_height_m: 1473}
        - {value: 0.2, paper_runout_m: 4175, paper_fall_height_m: 1362}
        - {value: 0.3, paper_runout_m: 3708, paper_fall_height_m: 1346}
        - {value: 0.4, paper_runout_m: 3634, paper_fall_height_m: 1341}
