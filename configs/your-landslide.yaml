# Your own landslide from GIS files (docs/your-landslide.md): copy this file beside your data,
# point the three files below at it, and run
#   rockslide run your-landslide.yaml
# Relative paths start at this file's folder. Every option and its unit: rockslide stages.
# The test tests/regression/cli_user_site.cpp runs this very file on a synthetic valley in UTM
# zone 11N (with a small particle count), so every key here is known to work.
run: my-landslide
output_dir: outputs
threads: 2
stages: [terrain.site, terrain.ingest, terrain.mesh, terrain.products, source, simulate, analyse, render]

terrain:
  site:
    kind: files
    dem: my-landslide/dem.tif                  # the surface the flow runs on; any GDAL raster, any CRS
    release: my-landslide/release.gpkg         # polygons, one per part; attributes part, name, release_time_s, vx/vy/vz_m_s
    thickness: my-landslide/release_thickness.tif   # vertical thickness on top of the DEM (or thickness_m: 20,
                                               # or slip_surface: slip.tif under a pre-event DEM)
    # path: my-landslide/path.geojson          # null: derived from the DEM, written to terrain.site/inputs/path.geojson
    # profiles: my-landslide/profiles.geojson  # null: three sections across the path
    # points: my-landslide/points.geojson      # monitoring points: arrival, peak speed, deposit, speed history
  ingest:
    dem: site                                  # the site's DEM (reprojected and cropped by terrain.site)
  mesh:
    target_triangles: 20000                    # wall triangles; the mesh refines along the path

source:
  particle_count: 5000                         # spheres in the release (the packing says when too few)

simulate:
  end_time_s: 120                              # or until the mass is at rest (stop_kinetic_fraction)
  wall_friction: 0.25                          # basal friction: the back-analysis's main unknown
  ball_friction: 0.35
  rolling_friction: 0.1                        # without it spheres roll on and never stop
  snapshot_interval_s: 5

# analyse:
#   observation: my-landslide/observed/        # an observed deposit to compare with (docs/observation.md)

render:
  snapshot_times_s: [5, 10, 20, 40, 80, 120]
  monitor_frame: local                         # east/north/up (the paper's X/Y/Z frame is Wenjiagou's)
  mp4: false
