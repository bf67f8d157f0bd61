# The synthetic chute (terrain.site kind "chute") run to rest: 150 bonded particles released on
# the 33 deg chute stop on the floor below it in about 30 s. The diagnosis's fast case: its twins
# and the CTest diagnosis label run it dozens of times (about 5 s per run on one core).
# Run with:  rockslide run configs/diagnosis-chute.yaml
run: diagnosis-chute
description: chute test site, 150 bonded particles, to rest (about 30 s)
threads: 1
stages: [terrain.site, terrain.ingest, terrain.mesh, terrain.products, source, simulate, analyse]
terrain:
  site: {kind: chute}
  ingest: {dem: site}
  mesh: {target_triangles: 3000}
source:
  particle_count: 150
  monitors: [2, 2, 3]
simulate:
  end_time_s: 45
  release_times_s: [0, 0.5, 1.0]
  frame_y_azimuth_deg: 270
  wall_friction: 0.5
  rolling_friction: 0.5
  timestep_safety: 0.5
  timestep_update_interval_steps: 500
  stop_hold_s: 1
  snapshot_interval_s: 1
  checkpoint_interval_s: 10
