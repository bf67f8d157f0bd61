# A tiny bonded-mass run on the synthetic chute test site (terrain.site kind "chute"): 150
# particles for 3 s through every stage, in seconds. The regression test runs it through the CLI.
# Run with:  rockslide run configs/tiny_chute.yaml
run: tiny-chute
description: chute test site, 150 bonded particles, 3 s
threads: 2
stages: [terrain.site, terrain.ingest, terrain.mesh, terrain.products, source, simulate, analyse, render]
terrain:
  site: {kind: chute}
  ingest: {dem: site}
  mesh: {target_triangles: 3000}   # the chute grid has 4,582 triangles at full resolution
source:
  particle_count: 150
  monitors: [2, 2, 3]
simulate:
  end_time_s: 3
  release_times_s: [0, 0.5, 1.0]
  frame_y_azimuth_deg: 270
  timestep_safety: 0.5
  snapshot_interval_s: 0.5
  checkpoint_interval_s: 1
render:
  width_px: 800
  height_px: 600
  animation_width_px: 480
  snapshot_times_s: [0.5, 1, 1.5, 2, 3]
  mp4: false
