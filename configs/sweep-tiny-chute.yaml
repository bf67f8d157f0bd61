# A sweep of the tiny chute run to rest (configs/diagnosis-chute.yaml: 150 bonded particles, wall
# friction 0.5; 2-4 s a run on one thread): what the test of `rockslide sweep --jobs N` runs
# (tests/regression/cli_sweep_jobs.cpp: the tables of --jobs 1 and --jobs 2 are equal, bit for
# bit). Five variants, four distinct simulations: wall friction 0.5 and bond strength 2 MPa are
# the base config's own values, so those two variants are one run.
#   rockslide sweep configs/sweep-tiny-chute.yaml --jobs 2 --threads 1
sweep:
  base_config: diagnosis-chute.yaml
  run_prefix: sweep-tiny-chute
  runout_field: runout_m
  fall_height_field: fall_height_m
  groups:
    - parameter: wall friction
      key: simulate.wall_friction
      unit: "1"
      trend: decreasing
      variants:
        - {value: 0.3}
        - {value: 0.5}
        - {value: 0.7}
    - parameter: parallel bond strength
      keys: [simulate.pb_tensile_strength_pa, simulate.pb_shear_strength_pa]
      unit: Pa
      display_unit: MPa
      display_scale: 1.0e-6
      variants:
        - {value: 0.0}
        - {value: 2.0e6}
