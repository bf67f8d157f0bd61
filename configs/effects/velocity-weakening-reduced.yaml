# Velocity-weakening basal friction on the reduced Wenjiagou model (configs/reduced.yaml,
# 2,000 particles, the whole event): the ball-wall friction falls with the slip speed U as
# mu(U) = mu_w + (mu_s - mu_w) / (1 + U / U_w) (the form of Lucas, Mangeney & Ampuero 2014,
# Nature Communications 5:3417), from the best fit's mu_s = wall_friction = 0.2 at rest to
# half of it, mu_w = 0.1, well above U_w = 4 m/s (illustrative values: the effect a diagnosis
# tests, not a calibration). Ball-ball contacts stay Coulomb (simulate.ball_weak_friction).
# Run with:  rockslide run configs/effects/velocity-weakening-reduced.yaml
run: wenjiagou-reduced-velocity-weakening
description: Wenjiagou, 2,000 particles, whole event, velocity-weakening basal friction (mu_s 0.2, mu_w 0.1, U_w 4 m/s)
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
  velocity_weakening: true
  weak_friction: 0.1
  weakening_speed_m_per_s: 4.0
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
