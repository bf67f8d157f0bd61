# A tiny synthetic chute (a few hundred particles, seconds to run): the regression and image
# tests run the whole pipeline on it. Run with:  rockslide run configs/tiny_chute.yaml
run: tiny-chute
output_dir: outputs
threads: 2
stages: [terrain.site, terrain.ingest, terrain.mesh, terrain.products, source, simulate, analyse, render]

terrain:
  site:
    kind: chute
  mesh:
    target_triangles: 2000

source:
  particle_count: 300
  seed: 7

simulate:
  end_time_s: 20
  release_times_s: [0, 1, 2]
  frame_y_azimuth_deg: 270
  snapshot_interval_s: 1.0
  checkpoint_interval_s: 2.0

render:
  width_px: 800
  height_px: 600
  animation_width_px: 480
  snapshot_times_s: [1, 2, 5, 10, 20]
  mp4: false
