# The Table 4 sweep on the 2,000-particle model (configs/reduced.yaml): the same variants,
# 30-80 s each on one core, for trends and the back-analysis; the full-resolution sweep is
# configs/sweep-table4.yaml (about 4-6 min a variant on 2 cores).
#
# The paper's Table 4 parameter study (run-out distance and fall height against wall friction,
# parallel bond strength and contact stiffness), one parameter varied at a time around the best
# fit (wall friction 0.2, bond strength 2 MPa, contact stiffness 2e8 kN/m).
#   rockslide sweep configs/sweep-table4-reduced.yaml      -> <output_dir>/table4/table4.{md,csv,json}
# Values are SI, as the config keys take them; display_scale/display_unit give the paper's units.
# Variants share every stage whose key does not change (the terrain stages always; the source
# stage too unless the varied key belongs to it).
# Keys as declared by the simulate stage (branch bonds: stages/SimulateStage.cpp).
sweep:
  base_config: reduced.yaml
  run_prefix: table4-reduced
  # metrics.json fields used as run-out and fall height. Our Wenjiagou reconstruction lays the
  # thalweg out 4170 m long with a 1360 m drop from the crown to the field toe (the field values
  # read as travel along the bent valley; site.json "field_toe"), so the along-path toe is what
  # compares with the paper. The path polyline runs on across the river, so a run-out longer than
  # the field's is measured, not capped at 4170 m. runout_m / fall_height_m (straight line
  # crown -> farthest cell) are in every metrics.json as well.
  runout_field: path_runout_m
  fall_height_field: path_fall_height_m
  field_runout_m: 4170            # Huang (2010)
  field_fall_height_m: 1360
  groups:
    - parameter: wall friction
      key: simulate.wall_friction
      unit: "1"
      trend: decreasing
      variants:
        - {value: 0.1, paper_runout_m: 4547, paper_fall_height_m: 1473}
        - {value: 0.2, paper_runout_m: 4175, paper_fall_height_m: 1362}
        - {value: 0.3, paper_runout_m: 3708, paper_fall_height_m: 1346}
        - {value: 0.4, paper_runout_m: 3634, paper_fall_height_m: 1341}
    - parameter: parallel bond strength
      keys: [simulate.pb_tensile_strength_pa, simulate.pb_shear_strength_pa]
      unit: Pa
      display_unit: MPa
      display_scale: 1.0e-6
      trend: decreasing
      variants:
        - {value: 0.0, paper_runout_m: 4240, paper_fall_height_m: 1368}
        - {value: 2.0e6, paper_runout_m: 4168, paper_fall_height_m: 1361}
        - {value: 2.0e7, paper_runout_m: 4082, paper_fall_height_m: 1357}
    - parameter: contact stiffness
      keys: [simulate.contact_normal_stiffness_n_per_m, simulate.contact_shear_stiffness_n_per_m]
      unit: N/m
      display_unit: kN/m
      display_scale: 1.0e-3
      trend: increasing
      variants:
        - {value: 2.0e10, paper_runout_m: 4125, paper_fall_height_m: 1380}
        - {value: 2.0e11, paper_runout_m: 4167, paper_fall_height_m: 1363}
        - {value: 2.0e12, paper_runout_m: 4193, paper_fall_height_m: 1352}
