# The Wenjiagou avalanche at 2,000 particles through the whole event: the small configuration
# the parameter sweep (configs/sweep-table4-reduced.yaml), the back-analysis and the diagnosis
# run many times. Same physics as configs/wenjiagou.yaml (best fit, rolling resistance 0.1),
# spheres about 1.8x larger; 40-50 s on one core.
# Run with:  rockslide run configs/reduced.yaml
run: wenjiagou-reduced
description: Wenjiagou, 2,000 particles, whole event (to rest or 160 s), best-fit micro-parameters
threads: 1
stages: [terrain.site, terrain.ingest, terrain.mesh, terrain.products, source, simulate, analyse, render]
terrain:
  site: {kind: wenjiagou}
  ingest: {dem: site, max_resolution_m: 30}
  mesh: {target_triangles: 13146}
source:
  particle_count: 2000
  radius_ratio: 1.66
simulate:
  end_time_s: 160
  release_times_s: [0, 5, 10]
  initial_velocities: [[-0.15, 0.18, -0.18], [-0.26, 0.22, -0.26], [-0.36, 0.21, -0.31]]  # parts I, II, III
  frame_y_azimuth_deg: 320
  contact_normal_stiffness_n_per_m: 2.0e11
  contact_shear_stiffness_n_per_m: 2.0e11
  ball_friction: 0.35
  wall_friction: 0.2
  rolling_friction: 0.1
  pb_radius_multiplier: 0.5
  pb_normal_stiffness_n_per_m3: 1.6e10
  pb_shear_stiffness_n_per_m3: 1.6e10
  pb_tensile_strength_pa: 2.0e6
  pb_shear_strength_pa: 2.0e6
  snapshot_interval_s: 5.0
  checkpoint_interval_s: 20.0
  timestep_safety: 0.5
render:
  snapshot_times_s: [5, 10, 15, 30, 40, 70, 115]
