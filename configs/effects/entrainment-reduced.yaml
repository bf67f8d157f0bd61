# Basal entrainment on the reduced Wenjiagou model (configs/reduced.yaml, 2,000 particles, the
# whole event): the valley floor (surface class 2) carries an erodible fill 15 m deep, of bulk
# density 2,000 kg/m^3, eroded by the natural exponential growth law E = Es h v (McDougall &
# Hungr 2005; Hungr & McDougall 2009) at the rate a DAN3D back-analysis implies: a source of
# 27.5 Mm^3 growing to a deposit of ~49 Mm^3 over the 4,170 m path, Es = ln(49 / 27.5) / 4170 m
# = 1.4e-4 per m. Only the valley floor is erodible and a DEM particle erodes only where it
# touches the bed, so the growth is less than exp(Es x 4,170 m): summary.json's `entrainment`
# says how much (source, entrained and deposit volume); simulate/erosion_depth.tif where.
# Run with:  rockslide run configs/effects/entrainment-reduced.yaml
run: wenjiagou-reduced-entrainment
description: Wenjiagou, 2,000 particles, whole event, basal entrainment of the valley floor (Es 1.4e-4 1/m)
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
  entrainment_growth_rate_per_m: 1.4e-4
  entrainment_depth_by_surface_m: {"2": 15.0}
  entrainment_bed_density_kg_m3: 2000
  entrainment_interval_steps: 100
render:
  snapshot_times_s: [5, 10, 15, 30, 40, 70, 115]
