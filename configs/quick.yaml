# Quick look at the Wenjiagou avalanche: the best-fit physics on the embedded terrain with
# ~2,000 particles (larger spheres) and a short span, for trying things out. The full event
# (configs/wenjiagou.yaml: 12,500 particles, 115 s) takes hours on a 2-core machine; this
# runs source + simulate in about 30 s (measured 28 s wall on the shared 2-core machine) and shows
# part I setting off (peak 18 m/s at 2 s). Lengthen simulate.end_time_s to follow it further
# (about 11 s of wall time per simulated second here).
run: quick
description: Wenjiagou, 2,000 particles, first 2 s, best-fit micro-parameters
threads: 2
stages: [terrain.site, terrain.ingest, terrain.mesh, source, simulate]
terrain:
  site: {kind: wenjiagou}
  ingest: {dem: site}
source:
  particle_count: 2000
simulate:
  end_time_s: 2
  timestep_safety: 0.5       # stable: the critical step already sums every bond's stiffness
  snapshot_interval_s: 2
  checkpoint_interval_s: 5
