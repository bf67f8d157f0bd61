# A quick look at the Wenjiagou avalanche for trying things out: the best-fit physics on the
# embedded terrain with about 2,000 particles (larger spheres, same source volume) and the first
# 5 s of motion, through every stage. The full event (configs/wenjiagou.yaml: 12,500 particles,
# to rest) takes about half an hour on a 2-core machine (see README); configs/reduced.yaml
# follows these 2,000 particles through the whole event in a few minutes.
# Run with:  rockslide run configs/quick.yaml
run: wenjiagou-quick
description: Wenjiagou, 2,000 particles, first 5 s, best-fit micro-parameters
threads: 2
stages: [terrain.site, terrain.ingest, terrain.mesh, terrain.products, source, simulate, analyse, render]
terrain:
  site: {kind: wenjiagou}
  ingest: {dem: site}
source:
  particle_count: 2000
simulate:
  end_time_s: 5
  rolling_friction: 0.1      # as configs/wenjiagou.yaml (not a paper parameter: see there)
  timestep_safety: 0.5       # stable: the critical step already sums every bond's stiffness
  snapshot_interval_s: 1
  checkpoint_interval_s: 5
render:
  snapshot_times_s: [1, 2, 3, 4, 5]
