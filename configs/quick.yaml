# Quick look at the Wenjiagou avalanche: the best-fit physics on the embedded terrain with
# ~2,000 particles (larger spheres) and a short span, for trying things out. The full event
# (configs/wenjiagou.yaml: 12,500 particles, 115 s) takes hours on a 2-core machine; this
# finishes the simulate stage in about a minute (measured: see the bonds report) and shows the
# release and the first slide. Lengthen simulate.end_time_s to follow it further.
run: quick
description: Wenjiagou, 2,000 particles, first 10 s, best-fit micro-parameters
threads: 2
stages: [terrain.site, terrain.ingest, terrain.mesh, source, simulate]
terrain:
  site: {kind: wenjiagou}
  ingest: {dem: site}
source:
  particle_count: 2000
simulate:
  end_time_s: 10
  timestep_safety: 0.5       # stable: the critical step already sums every bond's stiffness
  snapshot_interval_s: 2
  checkpoint_interval_s: 5
