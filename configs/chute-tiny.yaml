# Tiny bonded-mass run on the chute test site (terrain.site kind "chute"): a few hundred
# particles for a few seconds, for regression and image tests.
run: chute-tiny
description: chute test site, 150 bonded particles, 3 s
threads: 2
stages: [terrain.site, terrain.ingest, terrain.mesh, source, simulate]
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
  timestep_safety: 0.5
  snapshot_interval_s: 0.5
  checkpoint_interval_s: 1
