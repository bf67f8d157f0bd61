# The Wenjiagou rock avalanche (2008, Mianzhu, Sichuan): the paper's best fit on the embedded
# reconstructed terrain. Run with:  rockslide run configs/wenjiagou.yaml
# Every option and its unit: rockslide stages. Values not given take the stage's default,
# which is the paper's value where the paper gives one (docs/wenjiagou-site.md).
run: wenjiagou
output_dir: outputs
threads: 2
stages: [terrain.site, terrain.ingest, terrain.mesh, terrain.products, source, simulate, analyse, render]

terrain:
  site:
    kind: wenjiagou          # the embedded reconstruction (no copy of the real DEM exists here)
  ingest:
    dem: site                # the site's DEM (with the real GeoTIFF: terrain.site kind files, docs/your-landslide.md)
    max_resolution_m: 30
  mesh:
    target_triangles: 13146  # as in the paper

source:
  particle_count: 12500      # 23 million m3 in the paper
  radius_ratio: 1.66

simulate:
  # The paper follows the motion for 115 s. The run goes on until the mass has stopped: 5 s after
  # every part has (95 % of its particles below 0.5 m/s: stop_hold_s, stop_speed_m_s; about 126 s),
  # or its kinetic energy is below 1e-4 of its peak, or 160 s; the figures still show 115 s.
  end_time_s: 160
  release_times_s: [0, 5, 10]          # parts I, II, III start 5 s apart (null: the site's, the same)
  # Table 3 (Shi 2014), the paper's X/Y/Z; +Y points along frame_y_azimuth_deg, +X 90 deg
  # clockwise from it, Z up (the site's own, null, are the same values east/north/up).
  initial_velocities: [[-0.15, 0.18, -0.18], [-0.26, 0.22, -0.26], [-0.36, 0.21, -0.31]]  # parts I, II, III
  frame_y_azimuth_deg: 320             # the dip direction of the slip plane
  contact_normal_stiffness_n_per_m: 2.0e11   # 2e8 kN/m (best fit)
  contact_shear_stiffness_n_per_m: 2.0e11
  ball_friction: 0.35
  wall_friction: 0.2                   # best fit
  # NOT a parameter of the paper: rolling resistance mu_r (constant directional torque, capped
  # so it never reverses the rolling). Without it the unbonded spheres roll on almost without
  # loss (a rolling sphere does not slide on the wall, so wall friction does not act), the
  # mass never stops and single spheres roll up and down the valley sides. mu_r = 0.1 gives
  # the paper's run-out on the 2,000-particle model (4141 m against 4168 m) with the mass at
  # rest by ~135 s. --set simulate.rolling_friction=0 runs the paper's model as published.
  rolling_friction: 0.1
  pb_radius_multiplier: 0.5
  pb_normal_stiffness_n_per_m3: 1.6e10
  pb_shear_stiffness_n_per_m3: 1.6e10
  pb_tensile_strength_pa: 2.0e6        # best fit 2 MPa
  pb_shear_strength_pa: 2.0e6
  snapshot_interval_s: 1.0
  checkpoint_interval_s: 5.0          # a killed run resumes from the last one
  timestep_safety: 0.5                 # of sqrt(m/k) with k summing every contact and bond spring

render:
  snapshot_times_s: [5, 10, 15, 30, 40, 70, 115]
