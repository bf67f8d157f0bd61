# The file contract of rockslide: every file each stage writes, every HDF5 dataset (type, shape,
# units, frame, description) and every JSON key. Written once, here. CONTRACTS.md is rendered
# from it, and tests/regression/contracts_outputs.cpp checks real stage outputs against it
# (every declared file present and nothing undeclared; each dataset's type, shape and its `units`
# and `description` attributes equal to the values here; every JSON key present, with its type,
# and no key that is not here).
#
# Schema. stages.<stage>.files.<path> (a path inside the stage folder; `*` matches within one
# folder level) has: format (hdf5, json, geotiff, png, csv, geojson, gpkg, vtp, pvd, md, yaml),
# description, and `when` if it is written only under a condition. Rasters: units, frame.
# hdf5: attributes (of the root group), groups.<pattern>.attributes, datasets.<path> with type
# (float64, float32, int32, int64, uint8), shape (symbols such as n, T stand for one length
# throughout the file, or throughout the group for a path with `*`; numbers are fixed lengths), units ("1" for pure numbers, counts, indices
# and codes), frame (one of `frames`, or "-") and description (both equal the dataset's
# attributes). json: keys.<key> with type (string, number, integer, boolean, array, object,
# null; "a|b" for either), units, description, keys (an object's keys; no others may appear
# unless `open: true`), items (an array's elements), length. csv: columns, in order.
description: >-
  What each stage of a run writes to its folder (`outputs/<run>/<stage>/`, a link to
  `outputs/.stages/<stage>-<key>/`). Inside the code all quantities are SI; so are the files.
  Indices are 0-based. Source parts are numbered 1..P, any P >= 1, without gaps (P, the largest
  id in source.h5's /particles/part; names in terrain.site's site.json, release.parts):
  Wenjiagou's 1, 2, 3 are the paper's I, II, III.

frames:
  local: >-
    the simulation's frame: x east, y north, z up (elevation), in m, with the origin at the
    DEM's south-west corner: x = easting - origin_x, y = northing - origin_y (the file's
    origin_x, origin_y attributes)
  crs: >-
    the DEM's projected CRS (EPSG code in the file's epsg attribute or metadata), easting and
    northing in m (EPSG:32648, UTM 48N, for Wenjiagou)
  paper: >-
    the paper's X/Y/Z: +Y along the azimuth frame_y_azimuth_deg (320 deg, the slip plane's dip
    direction, for Wenjiagou), +X 90 deg clockwise from it, Z up
  grid: >-
    the DEM grid: rows x cols, row 0 at the north edge, column 0 at the west edge; cell size and
    the north-west corner in the file's attributes (crs)
  path: >-
    chainage: distance along the path polyline of site.json from the crown, in m; past the
    polyline's last vertex it runs on along the last segment

hdf5_note: >-
  Every HDF5 file also carries the provenance of the stage that wrote it as string attributes
  of its root group, and every dataset carries `units` and `description` string attributes.
hdf5_root_attributes:
  rockslide_stage: {description: the stage that wrote the file}
  rockslide_stage_key: {description: "that stage's key (SHA-256 of its name, version, options and inputs)"}
  rockslide_config_hash: {description: SHA-256 of the effective config}
  rockslide_config_file: {description: the config file's path}
  rockslide_code_version: {description: "rockslide version and git commit"}
  rockslide_created_utc: {description: "creation time, ISO 8601, UTC"}
  rockslide_inputs: {description: "the input stages' keys, as stage=key;stage=key"}

run_folder:
  description: >-
    `outputs/<run>/` holds one link per stage (to the stage folder of the current key) and the
    run's log.
  files:
    run.json:
      format: json
      description: the effective config and what ran, was up to date or failed, and why
      keys:
        config_file: {type: string, description: the config file's absolute path}
        config_hash: {type: string, description: SHA-256 of the effective config}
        code_version: {type: string, description: rockslide version and git commit}
        threads: {type: integer, description: threads used}
        started_utc: {type: string, description: "start time, ISO 8601, UTC"}
        host: {type: string, description: the machine the run ran on}
        mpi_rank: {type: integer, description: "the rank of the mpirun ensemble (sweep, backanalyse, diagnose) that started this run", when: a rank of an mpirun job started the run}
        finished_utc: {type: string, description: "end time, ISO 8601, UTC", when: the run did not fail}
        config: {type: object, open: true, description: "the effective config: every stage's options resolved, defaults included"}
        stages:
          type: array
          description: one entry per stage, in order
          items:
            type: object
            keys:
              stage: {type: string, description: the stage's name}
              key: {type: string, description: the stage's key}
              status: {type: string, description: "ran, up to date or failed"}
              seconds: {type: number, units: s, description: wall time, when: status is ran}
              error: {type: string, description: the error message, when: status is failed}
              made_by: {type: string, description: "\"another process\": one beside this run (a --jobs sweep, another host on the output folder) computed it while this run waited on its stage lock", when: another process computed the stage}
        failed:
          type: object
          when: a stage failed
          description: the first failure
          keys:
            stage: {type: string, description: the stage that failed}
            error: {type: string, description: the error message}
            provenance: {type: object, like: provenance, description: the failed stage's provenance}

objects:
  provenance:
    description: "Every JSON output's `provenance` object: what made it (the HDF5 files hold the same as root attributes)."
    keys:
      stage: {type: string, description: the stage}
      stage_key: {type: string, description: its key}
      config_hash: {type: string, description: SHA-256 of the effective config}
      config_file: {type: string, description: the config file's path}
      code_version: {type: string, description: rockslide version and git commit}
      inputs: {type: object, open: true, description: "the input stages' keys, by stage name"}
      created_utc: {type: string, description: "creation time, ISO 8601, UTC"}

every_stage:
  description: Besides its own files, every stage folder holds its manifest, written last.
  files:
    stage.json:
      format: json
      description: >-
        The manifest: what made this folder. A folder without it is not a finished stage.
      keys:
        stage: {type: string, description: the stage's name}
        stage_key: {type: string, description: the stage's key}
        options: {type: object, open: true, description: "the stage's resolved options (`rockslide stages` lists them)"}
        provenance: {type: object, like: provenance, description: the same provenance as in the stage's files}
        summary: {type: object, open: true, description: "the stage's headline numbers (a few keys of its JSON outputs)"}
        seconds: {type: number, units: s, description: the stage's wall time}
        threads: {type: integer, description: threads used}
        made_by: {type: string, description: "<host>-<pid> of the process that computed it (the holder of the stage lock, pipeline/StageLock.hpp)"}
        files:
          type: object
          open: true
          description: "each file the stage wrote, by its path inside the folder: a stage whose files no longer match runs again"
          values:
            type: object
            keys:
              size: {type: integer, units: bytes, description: the file's size}
              hash: {type: string, description: "sha256:<hex> of the file, or sha256-ends:<hex> of its size and first and last 64 KiB for a file over 128 KiB"}

stages:
  terrain.site:
    description: >-
      The site, in one form for every kind (files: a user's landslide from GIS files, see
      docs/your-landslide.md; wenjiagou: the reconstruction of docs/wenjiagou-site.md; chute: the
      test chute): the bed the flow runs on, the source and its parts, the path and the profile
      lines, and the same site as the GIS files a user gives (inputs/). The bundled kinds write
      inputs/ first and read the site back from it with kind files' reader, so every kind goes
      one way; their surface classes, crown and field toe come from the generator.
    files:
      dem.tif: {format: geotiff, units: m, frame: crs, description: "elevation of the bed the flow runs on (the sliding surface under the source), float32"}
      inputs/dem.tif: {format: geotiff, units: m, frame: crs, description: "the same bed as dem.tif, as terrain.site.dem reads it, float32"}
      inputs/release.geojson: {format: geojson, frame: crs, description: "the release parts as polygons with the attributes kind files reads: part, name, release_time_s, vx_m_s, vy_m_s, vz_m_s, monitors"}
      inputs/release_thickness.tif: {format: geotiff, units: m, frame: crs, description: "the release's vertical thickness on top of dem.tif, float32 (the same as source_thickness.tif)"}
      inputs/path.geojson: {format: geojson, frame: crs, description: "the path as one LineString, crown first (derived from the DEM when a user gave none: edit it and give it back as terrain.site.path)", when: the site has a path}
      inputs/profiles.geojson: {format: geojson, frame: crs, description: "the profile lines as LineStrings with a name", when: the site has profile lines}
      inputs/points.geojson: {format: geojson, frame: crs, description: "the monitoring points as Points with a name", when: the site has monitoring points}
      site_inputs.json:
        format: json
        description: what terrain.site read and derived
        keys:
          kind: {type: string, description: "files, wenjiagou or chute"}
          dem: {type: object, open: true, description: "the DEM's ingest (as terrain.ingest's ingest.json: CRS, reprojection, crop, holes filled)"}
          parts: {type: array, description: "per part: part, name, cells, volume_m3, release_time_s, monitors"}
          points: {type: integer, description: "monitoring points read (terrain.site.points)"}
          thickness: {type: object, open: true, description: "the thickness input: uniform_m, raster or slip_surface"}
          volume_m3: {type: number, units: m^3, description: the release's volume}
          path: {type: string, description: "given or derived"}
          path_reversed: {type: boolean, description: the given path was reversed to start at the release, when: the given path ran towards the release}
          path_d8_cells: {type: integer, description: cells of the steepest-descent walk before smoothing, when: the path was derived}
          provenance: {type: object, like: provenance, description: the stage's provenance}
      source_thickness.tif: {format: geotiff, units: m, frame: crs, description: "source thickness, vertical; nodata outside the source"}
      source_parts.tif: {format: geotiff, units: "1", frame: crs, description: "source part of each cell (0 none, else the part's id 1..P), uint8"}
      surface_ids.tif: {format: geotiff, units: "1", frame: crs, description: "surface class of each cell (site.json surface_ids), uint8; the metadata names each id"}
      source_parts.geojson: {format: geojson, frame: crs, description: the source parts as polygons (FeatureCollection; a crs member names the EPSG code)}
      site.json:
        format: json
        description: the site's geometry and the numbers measured on it
        keys:
          kind: {type: string, description: "the site's kind: files, wenjiagou or chute"}
          epsg: {type: integer, description: the CRS's EPSG code}
          origin: {type: array, length: 2, units: m, description: "the DEM's south-west corner (crs): the local frame's origin"}
          resolution_m: {type: number, units: m, description: the DEM's cell size}
          size_cells: {type: array, length: 2, description: "the DEM's columns and rows"}
          path:
            type: array
            units: m
            description: "the travel path, crown first, as [easting, northing] vertices (crs); chainage is measured along it"
            items: {type: array, length: 2}
          field_toe:
            type: object
            description: where the field's deposit ends on the path
            keys:
              vertex: {type: integer, description: the path vertex at the field toe}
              point: {type: array, length: 2, units: m, description: "that vertex (crs)"}
              chainage_m: {type: number, units: m, description: its chainage (the field run-out along the path)}
          profiles:
            type: array
            description: the cross-section lines (the paper's I-I' ... VI-VI')
            items:
              type: object
              keys:
                name: {type: string, description: "the line's name"}
                from: {type: array, length: 2, units: m, description: "its start (crs)"}
                to: {type: array, length: 2, units: m, description: "its end (crs)"}
          points:
            type: array
            description: "the monitoring points (terrain.site.points; empty for the bundled sites)"
            items:
              type: object
              keys:
                name: {type: string, description: "the point's name"}
                point: {type: array, length: 2, units: m, description: "where it lies (crs)"}
          crown: {type: array, length: 3, units: m, description: "the source's crown: easting, northing (crs) and elevation"}
          release:
            type: object
            description: the source parts and how they are released
            keys:
              parts:
                type: array
                description: "one entry per source part, ids 1..P without gaps (any P >= 1; Wenjiagou: I, II, III)"
                items:
                  type: object
                  keys:
                    part: {type: integer, description: "the part's id, 1..P"}
                    name: {type: string, description: "the part's name in figures and metrics (Wenjiagou I, II, III; the chute the same)"}
                    area_m2: {type: number, units: m^2, description: plan area of the part's raster cells}
                    polygon_area_m2: {type: number, units: m^2, description: plan area of its polygon}
                    volume_m3: {type: number, units: m^3, description: its volume (thickness raster)}
                    mean_vertical_thickness_m: {type: number, units: m, description: volume / area}
                    release_time_s: {type: number, units: s, description: "when it is released (simulate.release_times_s null uses it)"}
                    initial_velocity_m_s: {type: array, length: 3, units: m/s, description: "its velocity at release, east, north, up (simulate.initial_velocities null uses it; Wenjiagou: Table 3's paper X/Y/Z turned to east/north/up with +Y at 320 deg)"}
                    monitors: {type: integer, description: "its monitoring particles (source.monitors null uses it; Wenjiagou 15, 16, 25)"}
                    polygon: {type: array, units: m, description: "its outline as [easting, northing] vertices (crs)"}
          surface_ids: {type: object, open: true, description: "surface class name -> id, as in surface_ids.tif and mesh.h5"}
          parameters: {type: object, open: true, description: "the generator's parameters (kind-specific)"}
          constraints: {type: object, open: true, description: "numbers measured on the written rasters (elevations, areas, volumes, path length and drop, slip-plane fit), to compare with the study's"}
          provenance: {type: object, like: provenance, description: the stage's provenance}

  terrain.ingest:
    description: >-
      The DEM the rest of the pipeline uses: terrain.site's or a user's GeoTIFF, in a projected
      CRS (a geographic one is reprojected to its UTM zone), cropped to terrain.ingest.domain or,
      when nodata reaches its border (a reprojection's wedges, a ragged margin), to the largest
      rectangle free of that nodata that holds terrain.ingest.contain's features; interior holes
      filled; resampled to at most max_resolution_m.
    files:
      dem.tif: {format: geotiff, units: m, frame: crs, description: "elevation, float32"}
      ingest.json:
        format: json
        description: what the ingest found and did
        keys:
          file: {type: string, description: the DEM file read}
          driver: {type: string, description: its GDAL driver}
          source_crs: {type: string, description: its CRS as read}
          crs: {type: string, description: the output CRS}
          epsg: {type: integer, description: the output CRS's EPSG code}
          reprojected: {type: boolean, description: whether it was reprojected}
          cropped: {type: boolean, description: "whether it was cropped (crop.reason says why)"}
          cols: {type: integer, description: columns}
          rows: {type: integer, description: rows}
          resolution_m: {type: number, units: m, description: cell size}
          extent: {type: array, length: 4, units: m, description: "west, south, east, north (crs)"}
          nodata_filled_cells: {type: integer, description: nodata cells filled by interpolation}
          nodata_filled_holes: {type: integer, description: "holes (4-connected nodata areas not touching the border) filled"}
          crop:
            type: object
            description: what the crop did
            keys:
              reason: {type: string, description: "none; domain (terrain.ingest.domain); edge_nodata (cropped automatically to the largest rectangle free of nodata connected to the border)"}
              uncropped_extent: {type: array, length: 4, units: m, description: "west, south, east, north before the crop, after any reprojection (crs)"}
              edge_nodata_cells: {type: integer, description: "nodata cells 4-connected to the border before the crop: all cropped away"}
              data_cells_cropped: {type: integer, description: cells with an elevation that the crop cut off}
              contain: {type: array, description: "terrain.ingest.contain: the files whose features the crop had to keep"}
              contain_extent: {type: array|null, length: 4, units: m, description: "west, south, east, north of those features (crs); null without contain files"}
          min_elevation_m: {type: number, units: m, description: lowest elevation}
          max_elevation_m: {type: number, units: m, description: highest elevation}
          source: {type: string, description: "where the DEM came from: terrain.site or file"}
          provenance: {type: object, like: provenance, description: the stage's provenance}

  terrain.mesh:
    description: The wall mesh of the simulation, a TIN fitted to the DEM.
    files:
      mesh.h5:
        format: hdf5
        description: the mesh the simulation's walls are made of
        attributes:
          origin_x: {units: m, description: easting of the local frame's origin (crs)}
          origin_y: {units: m, description: northing of the local frame's origin (crs)}
          epsg: {units: "1", description: the CRS's EPSG code}
          max_vertical_error_m: {units: m, description: largest vertical distance between mesh and DEM at the DEM's cell centres}
          rms_vertical_error_m: {units: m, description: RMS of that distance}
          method: {units: "-", description: the meshing method}
        datasets:
          /mesh/vertices:
            type: float64
            shape: [V, 3]
            units: m
            frame: local
            description: "the wall mesh's vertices (x, y, z), local frame"
            attributes: {frame: "the frame in words"}
          /mesh/triangles:
            type: int32
            shape: [F, 3]
            units: "1"
            frame: "-"
            description: "each triangle's three vertex indices (0-based)"
            attributes: {winding: "counter-clockwise seen from above (normals up)"}
          /mesh/surface_ids:
            type: int32
            shape: [F]
            units: "1"
            frame: "-"
            description: "each triangle's surface class (see the values attribute)"
            attributes: {values: "the names of the classes 0..6"}
      mesh.vtp: {format: vtp, frame: local, description: the same mesh for ParaView (surface ids as cell data)}
      mesh.json:
        format: json
        description: the mesh's size and accuracy
        keys:
          method: {type: string, description: the meshing method}
          triangles: {type: integer, description: number of triangles}
          vertices: {type: integer, description: number of vertices}
          target_triangles: {type: integer, description: the triangle count asked for}
          dem_samples: {type: integer, description: DEM cells the error is measured at}
          max_vertical_error_m: {type: number, units: m, description: largest vertical distance between mesh and DEM}
          rms_vertical_error_m: {type: number, units: m, description: its RMS}
          origin_x: {type: number, units: m, description: "easting of the local frame's origin (crs)"}
          origin_y: {type: number, units: m, description: "northing of the local frame's origin (crs)"}
          epsg: {type: integer, description: the CRS's EPSG code}
          frame: {type: string, description: the vertices' frame in words}
          surface_id_counts: {type: object, open: true, description: "triangles per surface class"}
          mesh_seconds: {type: number, units: s, description: time spent meshing}
          corridor:
            type: object
            when: terrain.mesh bounds the error along the path corridor
            description: the error bound along the travel path's corridor
            keys:
              buffer_m: {type: number, units: m, description: the corridor's half-width}
              bound_m: {type: number, units: m, description: the error bound asked for}
              max_vertical_error_m: {type: number, units: m, description: the largest error inside the corridor}
              samples: {type: integer, description: DEM cells inside the corridor}
              bound_met: {type: boolean, description: whether the bound holds}
          provenance: {type: object, like: provenance, description: the stage's provenance}

  terrain.products:
    description: Map products of the terrain for GIS use (QGIS opens them all).
    files:
      dem.tif: {format: geotiff, units: m, frame: crs, description: "elevation (terrain.ingest's), float32"}
      slope.tif: {format: geotiff, units: deg, frame: crs, description: "slope (Horn 1981), float32"}
      hillshade.tif: {format: geotiff, units: "1", frame: crs, description: "hillshade 1..255 (0 nodata), uint8"}
      source_thickness.tif: {format: geotiff, units: m, frame: crs, description: "source thickness, vertical (terrain.site's)"}
      source_parts.geojson: {format: geojson, frame: crs, description: "the source parts (terrain.site's) with this stage's provenance"}
      source_parts.gpkg: {format: gpkg, frame: crs, description: the same polygons as a GeoPackage layer source_parts}
      source_parts_wgs84.geojson: {format: geojson, frame: "WGS 84 longitude, latitude (RFC 7946)", description: the same polygons in WGS 84}
      path.geojson: {format: geojson, frame: crs, description: "the site's path (terrain.site's inputs/path.geojson) with this stage's provenance", when: the site has a path}
      profiles.geojson: {format: geojson, frame: crs, description: "the site's profile lines with this stage's provenance", when: the site has profile lines}

  source:
    description: >-
      The source packed with spheres (radii uniform between Rmin and radius_ratio Rmin), the
      monitoring points picked and neighbours within a part bonded.
    files:
      source.h5:
        format: hdf5
        description: the packed source, the input of simulate
        attributes:
          origin_x: {units: m, description: easting of the local frame's origin (crs)}
          origin_y: {units: m, description: northing of the local frame's origin (crs)}
          epsg: {units: "1", description: the CRS's EPSG code}
          porosity: {units: "1", description: "1 - solid volume / bulk volume of the source"}
          coordination_number: {units: "1", description: mean number of touching neighbours per particle}
          bulk_volume_m3: {units: m^3, description: the source's volume (thickness raster)}
          solid_volume_m3: {units: m^3, description: the spheres' volume}
        datasets:
          /particles/position: {type: float64, shape: [n, 3], units: m, frame: local, description: "packed particle centres (x, y, z), local frame"}
          /particles/radius: {type: float64, shape: [n], units: m, frame: "-", description: particle radii}
          /particles/part: {type: int32, shape: [n], units: "1", frame: "-", description: "source part of each particle, 1..P (site.json's release.parts; Wenjiagou 1 = I, 2 = II, 3 = III)"}
          /particles/monitor: {type: int32, shape: [n], units: "1", frame: "-", description: "0, or the monitoring point's number within its part (1-based)"}
          /bonds/pairs: {type: int32, shape: [b, 2], units: "1", frame: "-", description: "the two particle indices (0-based) of each parallel bond"}
      source.json:
        format: json
        description: the packing's numbers
        keys:
          particles: {type: integer, description: number of particles}
          bonds: {type: integer, description: number of parallel bonds}
          porosity: {type: number, units: "1", description: "1 - solid volume / bulk volume"}
          coordination_number: {type: number, units: "1", description: mean touching neighbours per particle}
          bond_coordination_number: {type: number, units: "1", description: mean bonds per particle}
          cross_scarp_neighbours_unbonded: {type: integer, description: "touching pairs across a part boundary (a scarp), left unbonded"}
          bulk_volume_m3: {type: number, units: m^3, description: the source's volume}
          solid_volume_m3: {type: number, units: m^3, description: the spheres' volume}
          radius_min_m: {type: number, units: m, description: smallest radius}
          radius_max_m: {type: number, units: m, description: largest radius}
          particles_per_part: {type: array, description: "particles in each source part 1..P"}
          growth_steps: {type: integer, description: radius growth steps of the packing}
          relaxation_sweeps: {type: integer, description: overlap relaxation sweeps of the packing}
          origin_x: {type: number, units: m, description: "easting of the local frame's origin (crs)"}
          origin_y: {type: number, units: m, description: "northing of the local frame's origin (crs)"}
          provenance: {type: object, like: provenance, description: the stage's provenance}

  simulate:
    description: >-
      The particle simulation: the source released part by part onto the wall mesh, until the
      end time or until the mass is at rest.
    files:
      simulation.h5:
        format: hdf5
        description: snapshots of every particle, the time series and the bonds' fate
        attributes:
          origin_x: {units: m, description: easting of the local frame's origin (crs)}
          origin_y: {units: m, description: northing of the local frame's origin (crs)}
          epsg: {units: "1", description: the CRS's EPSG code}
          n_particles: {units: "1", description: number of particles}
          frame_y_azimuth_deg: {units: deg, description: "azimuth of the paper frame's +Y"}
          timestep_s: {units: s, description: "the integration timestep at the end (it follows the state, simulate.timestep_update_interval_steps)"}
        datasets:
          /particles/radius: {type: float64, shape: [n], units: m, frame: "-", description: particle radii}
          /particles/part: {type: int32, shape: [n], units: "1", frame: "-", description: "source part of each particle, 1..P (site.json's release.parts; Wenjiagou 1 = I, 2 = II, 3 = III)"}
          /particles/density: {type: float64, shape: [n], units: kg/m^3, frame: "-", description: particle densities}
          /monitors/ids: {type: int32, shape: [M], units: "1", frame: "-", description: "the particle index (0-based) of each monitoring point, by part, then by number"}
          /monitors/part: {type: int32, shape: [M], units: "1", frame: "-", description: "the source part of each monitoring point"}
          /snapshots/time: {type: float64, shape: [S], units: s, frame: "-", description: "simulated time of each snapshot: the first step at or after each multiple of snapshot_interval_s, and the end"}
          /snapshots/position: {type: float64, shape: [S, n, 3], units: m, frame: local, description: "every particle's centre (x, y, z) at each snapshot"}
          /snapshots/velocity: {type: float64, shape: [S, n, 3], units: m/s, frame: local, description: "every particle's velocity (east, north, up) at each snapshot"}
          /bonds/pairs: {type: int32, shape: [b, 2], units: "1", frame: "-", description: "the two particle indices (0-based) of each parallel bond"}
          /bonds/break_time: {type: float64, shape: [b], units: s, frame: "-", description: "when each bond broke; NaN if intact at the end"}
          /bonds/break_mode: {type: int32, shape: [b], units: "1", frame: "-", description: "how each bond ended: 0 intact, 1 broken in tension, 2 in shear"}
          /series/time: {type: float64, shape: [T], units: s, frame: "-", description: "sample times of the series (every series_interval_s)"}
          /series/monitor_velocity: {type: float64, shape: [T, M, 3], units: m/s, frame: local, description: "each monitoring point's velocity (east, north, up)"}
          /series/monitor_velocity_paper: {type: float64, shape: [T, M, 3], units: m/s, frame: paper, description: "each monitoring point's velocity in the paper's X, Y, Z"}
          /series/broken_bonds: {type: float64, shape: [T], units: "1", frame: "-", description: number of bonds broken so far}
          /series/broken_bonds_by_part: {type: float64, shape: [T, P], units: "1", frame: "-", description: "number of bonds broken so far in each source part"}
          /series/kinetic_energy: {type: float64, shape: [T], units: J, frame: "-", description: "kinetic energy, translational plus rotational"}
          /series/potential_energy: {type: float64, shape: [T], units: J, frame: local, description: "gravitational potential energy, -m g . x summed (zero at the local origin)"}
          /series/elastic_energy: {type: float64, shape: [T], units: J, frame: "-", description: energy stored in contact and bond springs}
          /series/dissipated_friction: {type: float64, shape: [T], units: J, frame: "-", description: "energy dissipated by sliding friction and rolling resistance since the start"}
          /series/dissipated_damping: {type: float64, shape: [T], units: J, frame: "-", description: "energy dissipated by the contact dashpots since the start, plus the elastic energy released by broken bonds"}
          /series/max_speed: {type: float64, shape: [T], units: m/s, frame: "-", description: the fastest particle's speed}
          /series/mean_speed: {type: float64, shape: [T], units: m/s, frame: "-", description: mean particle speed}
          /series/front_position: {type: float64, shape: [T], units: m, frame: path, description: "the front: 99th percentile of the particles' chainage along the path; NaN without a path"}
          /series/part_speed_p95: {type: float64, shape: [T, P], units: m/s, frame: "-", description: "95th percentile of the particle speeds in each source part"}
          /parts/release_time: {type: float64, shape: [P], units: s, frame: "-", description: "release time of each source part (1..P)"}
          /series/entrained_volume: {type: float64, shape: [T], units: m^3, frame: "-", description: "bulk volume entrained from the bed so far (basal entrainment)", when: simulate.entrainment_growth_rate_per_m is above 0}
          /series/dissipated_entrainment: {type: float64, shape: [T], units: J, frame: "-", description: "energy dissipated so far bringing entrained bed material up to the flow's velocity", when: simulate.entrainment_growth_rate_per_m is above 0}
          /series/supplied_entrainment: {type: float64, shape: [T], units: J, frame: "-", description: "potential energy brought in so far by entrained mass, -dm g . x at the eroding particle (the budget subtracts it)", when: simulate.entrainment_growth_rate_per_m is above 0}
          /snapshots/volume_factor: {type: float64, shape: [S, n], units: "1", frame: "-", description: "each particle's carried volume over its sphere's volume (1 at the start; grows with entrainment)", when: simulate.entrainment_growth_rate_per_m is above 0}
          /parts/stop_time:
            type: float64
            shape: [P]
            units: s
            frame: "-"
            description: "stop time of each source part (see the definition attribute); NaN: still moving at the end, or never moved"
            attributes: {stop_speed_m_s: "m/s, the speed threshold of the definition", definition: "the stop time's definition in words"}
      friction_applied.tif: {format: geotiff, units: "1", frame: crs, description: "the ball-wall friction coefficient applied: each cell the friction of the wall triangle under its centre (the map's area-weighted average over the triangle, the surface's friction where the map has none)", when: simulate.wall_friction_map is given}
      erosion_depth.tif: {format: geotiff, units: m, frame: crs, description: "depth eroded from the bed per DEM cell by basal entrainment (the wall mesh itself is not lowered)", when: simulate.entrainment_growth_rate_per_m is above 0}
      summary.json:
        format: json
        description: the run's headline numbers
        keys:
          peak_speed_m_s: {type: number, units: m/s, description: the largest particle speed of the series}
          peak_speed_time_s: {type: number, units: s, description: when it occurred}
          part_stop_time_s:
            type: object
            open: true
            description: "when each part stopped, by its name (site.json's release.parts[].name: I, II, III for Wenjiagou): the first sample after its release from which its 95th-percentile speed, median-filtered over 1 s, stays below simulate.stop_speed_m_s (a knock shorter than 0.5 s does not restart it; /parts/stop_time's definition attribute); null if still moving at the end, or never released"
            values: {type: number|null, units: s, description: the part's stop time}
          bonds: {type: integer, description: number of parallel bonds}
          bonds_broken: {type: integer, description: bonds broken by the end}
          bonds_broken_tension: {type: integer, description: of which in tension}
          bonds_broken_fraction_20s: {type: number, units: "1", description: fraction of all bonds broken in the first 20 s}
          particles_lost: {type: integer, description: particles that left the simulation box}
          settle_largest_move_m: {type: number, units: m, description: the largest displacement of a particle while the source settled}
          settle_largest_move_radii: {type: number, units: "1", description: "the same in the moved sphere's radii (bounded by simulate.settle_max_move_radii)"}
          particles_lifted_above_mesh: {type: integer, description: particles lifted onto the mesh before settling}
          wall_time_s: {type: number, units: s, description: wall time of the run}
          loop_time_s: {type: number, units: s, description: "wall time of the time-stepping loop alone (no reading, settling or writing; a resumed run: since the resume)"}
          loop_steps: {type: integer, description: steps taken in that loop}
          particle_steps_per_s: {type: number, units: 1/s, description: "particles (fixed ones included) x loop_steps / loop_time_s: the engine's throughput (rockslide bench wenjiagou)"}
          threads: {type: integer, description: the engine's threads}
          neighbour_rebuilds: {type: integer, description: neighbour list builds in that loop}
          simulated_time_s: {type: number, units: s, description: simulated time reached}
          stopped_early: {type: boolean, description: "whether the run ended before simulate.end_time_s because the mass came to rest: every part stopped at least simulate.stop_hold_s before, or the kinetic energy fell below simulate.stop_kinetic_fraction of its peak"}
          timestep_s: {type: number, units: s, description: "the timestep at the end (derived from the state every simulate.timestep_update_interval_steps steps: it grows as bonds break)"}
          steps: {type: integer, description: steps run}
          final_front_position_m: {type: number|null, units: m, description: "the front's chainage at the end (/series/front_position)"}
          n_particles: {type: integer, description: number of particles}
          entrainment:
            type: object
            description: the volumes and energies of basal entrainment
            when: simulate.entrainment_growth_rate_per_m is above 0
            keys:
              source_volume_m3: {type: number, units: m^3, description: "the source's bulk volume (the particles' volume over one minus the porosity)"}
              entrained_volume_m3: {type: number, units: m^3, description: bulk volume eroded from the bed}
              entrained_mass_kg: {type: number, units: kg, description: mass eroded from the bed}
              deposit_volume_m3: {type: number, units: m^3, description: "the flow's bulk volume at the end, entrained material included"}
              work_of_entrainment_j: {type: number, units: J, description: "kinetic energy lost bringing the entrained mass up to speed"}
              supplied_energy_j: {type: number, units: J, description: "potential energy the entrained mass brought in at the particles"}
              lift_energy_j: {type: number, units: J, description: "of which the lift from the bed to the particle centres, which the representation gives without work"}
          provenance: {type: object, like: provenance, description: the stage's provenance}

  analyse:
    description: >-
      Deposit, run-out and motion analysis of simulate's result on the terrain (crs rasters on
      the DEM's grid), and the comparison with an observed deposit when one is given.
    files:
      deposit_thickness.tif: {format: geotiff, units: m, frame: crs, description: bulk deposit thickness at the end (metrics.json definitions.deposit_thickness)}
      post_event_dem.tif: {format: geotiff, units: m, frame: crs, description: sliding surface plus deposit}
      pre_event_surface.tif: {format: geotiff, units: m, frame: crs, description: sliding surface plus source}
      max_thickness.tif: {format: geotiff, units: m, frame: crs, description: largest flow thickness of any snapshot}
      max_velocity.tif: {format: geotiff, units: m/s, frame: crs, description: largest volume-weighted mean speed of any snapshot}
      residual_thickness.tif: {format: geotiff, units: m, frame: crs, description: simulated minus observed deposit thickness, when: the observation is a raster}
      confusion_classes.tif: {format: geotiff, units: "1", frame: crs, description: "the TP/FP/FN map of comparison.json's scores: 1 true positive (deposit in both), 2 false positive (simulated only), 3 false negative (observed only), 0 neither; nodata 255 where either raster has none", when: the observation has a raster or an outline}
      deposit_outline.geojson: {format: geojson, frame: crs, description: the deposit's outline (cells of thickness >= outline_thickness_m) as polygons}
      comparison.json:
        format: json
        when: analyse.observation is given
        description: the simulated deposit against the observed one (r.avaflow's and AIMEC's scores)
        keys:
          true_positive_cells: {type: number, description: cells deposit in both (a count), when: the observation has a raster or an outline}
          false_positive_cells: {type: number, description: cells deposit in the simulation only (a count), when: the observation has a raster or an outline}
          false_negative_cells: {type: number, description: cells deposit in the observation only (a count), when: the observation has a raster or an outline}
          true_negative_cells: {type: number, description: "cells deposit in neither, within the negative domain (a count; k (TP + FN) - FP for multiple_of_observed)", when: the observation has a raster or an outline}
          observed_area_m2: {type: number, units: m^2, description: observed deposit area, when: the observation has a raster or an outline}
          simulated_area_m2: {type: number, units: m^2, description: simulated deposit area, when: the observation has a raster or an outline}
          csi: {type: number|null, units: "1", description: critical success index, when: the observation has a raster or an outline}
          hss: {type: number|null, units: "1", description: Heidke skill score, when: the observation has a raster or an outline}
          d2pc: {type: number|null, units: "1", description: distance to the perfect classification, when: the observation has a raster or an outline}
          foc: {type: number|null, units: "1", description: factor of conservativeness, when: the observation has a raster or an outline}
          spi: {type: number|null, units: "1", description: "r.avaflow's synthetic performance index", when: the observation has a raster or an outline}
          excess_travel_distance_ratio: {type: number|null, units: "1", description: (L_sim - L_obs) / L_obs, when: the observation has a raster or an outline}
          true_positive_rate: {type: number|null, units: "1", description: TP / (TP + FN), when: the observation has a raster or an outline}
          false_positive_rate: {type: number|null, units: "1", description: FP / (FP + TN), when: the observation has a raster or an outline}
          negative_domain: {type: string, description: "grid or multiple_of_observed", when: the observation has a raster or an outline}
          negative_domain_multiple: {type: number, units: "1", description: k of multiple_of_observed, when: negative_domain is multiple_of_observed}
          simulated_threshold_m: {type: number, units: m, description: simulated cells count from this thickness, when: the observation has a raster or an outline}
          simulated_reach_m: {type: number|null, units: m, description: horizontal distance from the crown to the farthest simulated deposit cell, when: the observation has a raster or an outline}
          observed_reach_m: {type: number|null, units: m, description: the same for the observed deposit, when: the observation has a raster or an outline}
          observed_threshold_m: {type: number, units: m, description: observed cells count from this thickness, when: the observation is a raster}
          residual_mean_m: {type: number, units: m, description: mean of simulated minus observed thickness, when: the observation is a raster}
          residual_rms_m: {type: number, units: m, description: its RMS, when: the observation is a raster}
          residual_max_abs_m: {type: number, units: m, description: its largest magnitude, when: the observation is a raster}
          observed_volume_m3: {type: number, units: m^3, description: observed deposit volume, when: the observation is a raster}
          simulated_volume_m3: {type: number, units: m^3, description: simulated deposit volume, when: the observation is a raster}
          definitions: {type: object, open: true, description: each score's definition, when: the observation has a raster or an outline}
          observation: {type: string, description: "the observation: a file, or a folder (docs/observation.md)"}
          scalars:
            type: object
            open: true
            when: the observation is a folder
            description: "each scalar of observation.yaml (runout_m, ...) against the simulated one, by its key"
            values:
              type: object
              keys:
                observed_value: {type: number, description: "the observed value, in the key's unit"}
                observed_sigma: {type: number|null, description: its one-sigma uncertainty; null where none is given}
                simulated_value: {type: number|null, description: "the simulated value (metrics.json's simulated_key); null where the run has none"}
                simulated_key: {type: string, description: "the metrics.json key compared: path_runout_m (runout_m without a path), path_fall_height_m (fall_height_m), deposit_volume_m3, deposit_area_m2, duration_s"}
                difference: {type: number|null, description: simulated minus observed}
                z_score: {type: number|null, units: "1", description: difference / observed_sigma; null without a sigma}
          along_path:
            type: object
            when: the observation is a folder with deposit_thickness.tif and site.json has a path
            description: "the deposit volume along the path's chainage s (diagnosis/MassAlongPath.hpp): bins [bin_start_m + k bin_width_m, + bin_width_m), observed and simulated"
            keys:
              bin_start_m: {type: number, units: m, description: chainage of the first bin's start}
              bin_width_m: {type: number, units: m, description: "the bins' width (the DEM's cell size)"}
              observed_volume_m3: {type: array, units: m^3, description: observed deposit volume per bin}
              simulated_volume_m3: {type: array, units: m^3, description: simulated deposit volume per bin}
              observed_total_m3: {type: number, units: m^3, description: observed deposit volume}
              simulated_total_m3: {type: number, units: m^3, description: simulated deposit volume}
              volume_difference_m3: {type: number, units: m^3, description: simulated minus observed}
              observed_front_m: {type: number|null, units: m, description: "the observed deposit's front: the chainage with 99 % of its volume at or behind it"}
              observed_tail_m: {type: number|null, units: m, description: "its tail: 1 %"}
              simulated_front_m: {type: number|null, units: m, description: the same for the simulated deposit}
              simulated_tail_m: {type: number|null, units: m, description: the same for the simulated deposit}
              earth_movers_distance_m: {type: number|null, units: m, description: "integral |F_obs(s) - F_sim(s)| ds of the normalised cumulative volume distributions along s"}
              definitions: {type: object, open: true, description: the definitions in words}
          mass_beyond:
            type: array
            when: "observation.yaml has mass_beyond and site.json a path"
            description: each field statement against the simulated deposit
            items:
              type: object
              keys:
                chainage_m: {type: number, units: m, description: the statement's chainage along the site path}
                fraction_at_least: {type: number|null, units: "1", description: its lower bound; null where not stated}
                fraction_at_most: {type: number|null, units: "1", description: its upper bound; null where not stated}
                simulated_fraction: {type: number|null, units: "1", description: "the simulated deposit's volume beyond the chainage over its whole volume"}
                observed_fraction: {type: number|null, units: "1", description: the same for the observed raster; null without one}
                satisfied: {type: boolean, description: the simulated fraction lies within the stated bounds}
          points:
            type: array
            when: observation.yaml has points
            description: each point record against the run, at the DEM cell holding the point
            items:
              type: object
              keys:
                name: {type: string, description: the point's name}
                x: {type: number, units: m, description: its easting (crs)}
                y: {type: number, units: m, description: its northing (crs)}
                arrival:
                  type: object
                  units: s
                  description: "arrival time; simulated: the first snapshot at which the cell's volume-weighted mean speed reaches points_arrival_speed_m_s (to one snapshot interval), null if never"
                  keys:
                    observed_value: {type: number|null, description: "the observed value; null where the record has none"}
                    observed_sigma: {type: number|null, description: its one-sigma uncertainty; null where none is given}
                    simulated_value: {type: number|null, description: the simulated value; null where it is not defined}
                    difference: {type: number|null, description: simulated minus observed}
                    z_score: {type: number|null, units: "1", description: difference / observed_sigma}
                max_speed:
                  type: object
                  units: m/s
                  description: "largest speed; simulated: the cell's value of max_velocity.tif (largest volume-weighted mean speed of any snapshot)"
                  keys:
                    observed_value: {type: number|null, description: "the observed value; null where the record has none"}
                    observed_sigma: {type: number|null, description: its one-sigma uncertainty; null where none is given}
                    simulated_value: {type: number|null, description: the simulated value; null where it is not defined}
                    difference: {type: number|null, description: simulated minus observed}
                    z_score: {type: number|null, units: "1", description: difference / observed_sigma}
          points_arrival_speed_m_s: {type: number, units: m/s, description: "the speed from which debris counts as arrived in a point's cell (analyse.duration_speed_m_s)", when: observation.yaml has points}
          provenance: {type: object, like: provenance, description: the stage's provenance}
      metrics.json:
        format: json
        description: run-out, fall height, deposit and motion numbers, with their definitions
        keys:
          crown: {type: array, length: 3, units: m, description: "the crown the run-out is measured from: easting, northing (crs), elevation"}
          crown_from: {type: string, description: "site.json crown, or the highest source cell"}
          toe: {type: array, length: 3, units: m, description: "the toe: easting, northing (crs) and the ground elevation there"}
          toe_thickness_m: {type: number, units: m, description: the thickness from which a cell counts as deposit for the toe}
          runout_m: {type: number, units: m, description: horizontal distance from the crown to the toe}
          fall_height_m: {type: number, units: m, description: crown elevation minus the ground elevation at the toe}
          h_over_l: {type: number|null, units: "1", description: fall_height_m / runout_m}
          fahrboeschung_deg: {type: number, units: deg, description: atan(H / L)}
          path_runout_m: {type: number|null, units: m, description: "travel along the path to the farthest kept deposit cell: the run-out compared with the paper's Table 4"}
          path_fall_height_m: {type: number|null, units: m, description: crown elevation minus the ground at the path toe}
          path_toe: {type: array, length: 3, units: m, description: "the path toe: easting, northing (crs), ground elevation"}
          path_length_m: {type: number, units: m, description: "length of site.json's path polyline"}
          path_field_toe_chainage_m: {type: number, units: m, description: "the field toe's chainage (site.json field_toe)", when: site.json has a path}
          runout_mass_quantiles_m: {type: object, open: true, units: m, description: "quantile (as text, 0.5 ...) -> horizontal distance from the crown within which that fraction of the deposit lies"}
          deposit_area_m2: {type: number, units: m^2, description: cells at least area_thickness_m thick times the cell area}
          deposit_volume_m3: {type: number, units: m^3, description: bulk deposit volume}
          deposit_patches: {type: integer, description: 8-connected deposit patches}
          deposit_patches_kept_for_toe: {type: integer, description: those holding at least min_patch_volume_fraction of the deposit}
          deposit_solid_volume_m3: {type: number, units: m^3, description: "the spheres' volume on the grid"}
          particles_solid_volume_m3: {type: number, units: m^3, description: "the spheres' volume in all"}
          particles_off_grid: {type: integer, description: particles outside the DEM at the end}
          source_bulk_volume_m3: {type: number, units: m^3, description: the source's bulk volume on the grid}
          peak_speed_m_s: {type: number, units: m/s, description: "maximum of /series/max_speed"}
          peak_speed_time_s: {type: number, units: s, description: when it occurred}
          duration_s: {type: number|null, units: s, description: time after which the mean particle speed stays below stop_speed_m_s}
          motion:
            type: object
            description: the motion's numbers
            keys:
              peak_speed_m_s: {type: number, units: m/s, description: the largest particle speed}
              peak_speed_time_s: {type: number, units: s, description: when it occurred}
              duration_s: {type: number|null, units: s, description: as duration_s above}
              simulated_time_s: {type: number, units: s, description: the last sample's time}
              max_front_position_m: {type: number|null, units: m, description: "the front's largest chainage (/series/front_position)"}
              max_front_position_time_s: {type: number|null, units: s, description: when it was reached}
              parts:
                type: object
                open: true
                description: "per source part, by its name (site.json's release.parts[].name: I, II, III for Wenjiagou)"
                values:
                  type: object
                  keys:
                    monitors: {type: integer, description: "the part's monitoring points"}
                    stop_time_s: {type: number|null, units: s, description: "when the part stopped: the series sample after the last one, after its release, at which its 95th-percentile particle speed, median-filtered over a 1 s window centred on the sample, was at or above stop_speed_m_s (simulate's summary part_stop_time_s, the same definition); null if still moving at the end, never moved, or no part speed series"}
                    peak_monitor_speed_m_s: {type: number, units: m/s, description: the largest speed of its monitoring points}
                    peak_monitor_speed_time_s: {type: number, units: s, description: when it occurred}
                    peak_abs_vx_m_s: {type: number, units: m/s, description: "largest |vx| (east, local frame) of its monitoring points"}
                    peak_abs_vy_m_s: {type: number, units: m/s, description: "largest |vy| (north)"}
                    peak_up_vz_m_s: {type: number, units: m/s, description: "largest upward vz"}
                    peak_down_vz_m_s: {type: number, units: m/s, description: "largest downward vz, as a magnitude"}
          options: {type: object, open: true, description: the analyse options these numbers depend on}
          definitions: {type: object, open: true, description: each metric's definition in words}
          comparison:
            type: object
            when: analyse.observation is given
            description: "the scores of comparison.json, and with an observation folder its scalars"
            keys:
              csi: {type: number|null, units: "1", description: "comparison.json's csi", when: the observation has a raster or an outline}
              hss: {type: number|null, units: "1", description: "comparison.json's hss", when: the observation has a raster or an outline}
              d2pc: {type: number|null, units: "1", description: "comparison.json's d2pc", when: the observation has a raster or an outline}
              foc: {type: number|null, units: "1", description: "comparison.json's foc", when: the observation has a raster or an outline}
              spi: {type: number|null, units: "1", description: "comparison.json's spi", when: the observation has a raster or an outline}
              scalars: {type: object, open: true, description: "comparison.json's scalars (each observed scalar against the simulated one)", when: the observation is a folder}
              earth_movers_distance_m: {type: number|null, units: m, description: "comparison.json's along_path.earth_movers_distance_m", when: the observation is a folder with deposit_thickness.tif and site.json has a path}
              mass_beyond: {type: array, description: "comparison.json's mass_beyond", when: "observation.yaml has mass_beyond and site.json a path"}
              points: {type: array, description: "comparison.json's points", when: observation.yaml has points}
          points:
            type: array
            description: "the flow at each of the site's monitoring points (site.json's points), in their order"
            when: the site has monitoring points
            items:
              type: object
              keys:
                name: {type: string, description: "the point's name"}
                x: {type: number, units: m, description: easting (crs)}
                y: {type: number, units: m, description: northing (crs)}
                arrival_s: {type: number|null, units: s, description: "the first snapshot at which the cell's volume-weighted mean speed reaches points_arrival_speed_m_s (to one snapshot interval); null if never or off the grid"}
                max_speed_m_s: {type: number|null, units: m/s, description: "the run's peak speed in the point's cell (max_velocity.tif); null off the grid"}
                deposit_thickness_m: {type: number|null, units: m, description: "the deposit's bulk thickness in the point's cell (deposit_thickness.tif); null off the grid"}
          points_arrival_speed_m_s: {type: number, units: m/s, description: "the speed from which debris counts as arrived in a point's cell (analyse.duration_speed_m_s)", when: the site has monitoring points}
          provenance: {type: object, like: provenance, description: the stage's provenance}
      point_series.csv:
        format: csv
        when: the site has monitoring points
        description: "the speed history at the site's monitoring points, one row per snapshot: the column time_s (s), then one column \"<name> speed_m_s\" per point (m/s, the volume-weighted mean speed in its DEM cell; 0 where no debris)"
      profiles.csv:
        format: csv
        description: the cross-section profiles, one row per sample
        columns:
          profile: {description: "the line's name"}
          distance_m: {units: m, description: "distance from the line's start"}
          x: {units: m, description: easting (crs)}
          y: {units: m, description: northing (crs)}
          pre_event_m: {units: m, description: pre-event surface elevation; empty off the grid}
          post_event_m: {units: m, description: post-event surface elevation; empty off the grid}
          elevation_change_m: {units: m, description: post minus pre}
      profiles.h5:
        format: hdf5
        description: the same profiles, one group per line
        attributes:
          epsg: {units: "1", description: the CRS's EPSG code}
          count: {units: "1", description: number of profiles}
        groups:
          /profiles/*:
            description: one profile line (01, 02, ... in site.json order)
            attributes:
              name: {units: "-", description: "the line's name (I-I', ...)"}
              from_x: {units: m, description: easting of the line's start (crs)}
              from_y: {units: m, description: northing of the line's start (crs)}
              to_x: {units: m, description: easting of the line's end (crs)}
              to_y: {units: m, description: northing of the line's end (crs)}
        datasets:
          /profiles/*/distance: {type: float64, shape: [K], units: m, frame: "-", description: "distance of each sample from the line's start"}
          /profiles/*/x: {type: float64, shape: [K], units: m, frame: crs, description: "easting of each sample (CRS)"}
          /profiles/*/y: {type: float64, shape: [K], units: m, frame: crs, description: "northing of each sample (CRS)"}
          /profiles/*/pre_event: {type: float64, shape: [K], units: m, frame: "-", description: "pre-event surface elevation (sliding surface plus source); NaN off the grid"}
          /profiles/*/post_event: {type: float64, shape: [K], units: m, frame: "-", description: "post-event surface elevation (sliding surface plus deposit); NaN off the grid"}
      velocity_fields.h5:
        format: hdf5
        description: the speed field of every snapshot on the DEM's grid (Fig. 13), and every particle's speed
        attributes:
          origin_x: {units: m, description: easting of the local frame's origin (crs)}
          origin_y: {units: m, description: northing of the local frame's origin (crs)}
          epsg: {units: "1", description: the CRS's EPSG code}
          grid_west: {units: m, description: easting of the grid's west edge (crs)}
          grid_north: {units: m, description: northing of the grid's north edge (crs)}
          cell_size: {units: m, description: the grid's cell size}
        datasets:
          /time: {type: float64, shape: [S], units: s, frame: "-", description: simulated time of each snapshot}
          /grid/speed: {type: float32, shape: [S, R, C], units: m/s, frame: grid, description: "volume-weighted mean particle speed per DEM cell at each snapshot (row 0 north); 0 where none"}
          /particles/speed: {type: float32, shape: [S, n], units: m/s, frame: "-", description: "every particle's speed at each snapshot", when: "analyse.particle_speeds is true (the default)"}
          /particles/part: {type: int32, shape: [n], units: "1", frame: "-", description: "source part of each particle, 1..P (site.json's release.parts; Wenjiagou 1 = I, 2 = II, 3 = III)", when: "analyse.particle_speeds is true (the default)"}
      table4.md: {format: md, description: "this run's line in the form of the paper's Table 4, beside the paper's row for the same wall friction and the field values (Wenjiagou only)"}
      table4.csv:
        format: csv
        description: the same as CSV (`rockslide sweep` writes one row per variant)
        columns:
          parameter: {description: the parameter varied}
          value: {description: "its value, in SI units"}
          runout_m: {units: m, description: "path_runout_m of metrics.json"}
          fall_height_m: {units: m, description: "path_fall_height_m of metrics.json"}
          paper_runout_m: {units: m, description: "the paper's run-out for that value (Table 4); empty where it has none"}
          paper_fall_height_m: {units: m, description: "the paper's fall height for that value; empty where it has none"}
      table4.json:
        format: json
        description: the same with the field values and the trends (`rockslide sweep` writes all variants)
        keys:
          field_runout_m: {type: number|null, units: m, description: "the field run-out (4170 m at Wenjiagou); null elsewhere"}
          field_fall_height_m: {type: number|null, units: m, description: "the field fall height (1360 m at Wenjiagou); null elsewhere"}
          rows:
            type: array
            description: one row per run
            items:
              type: object
              keys:
                parameter: {type: string, description: the parameter varied}
                value: {type: number|null, description: "its value, in SI units"}
                display_value: {type: number|null, description: the value in the paper's unit}
                display_unit: {type: string, description: "that unit (\"\" if none)"}
                run: {type: string, description: the run (or stage) the row comes from}
                runout_m: {type: number|null, units: m, description: path run-out}
                fall_height_m: {type: number|null, units: m, description: path fall height}
                paper_runout_m: {type: number|null, units: m, description: "the paper's run-out"}
                paper_fall_height_m: {type: number|null, units: m, description: "the paper's fall height"}
                wall_time_s: {type: number|null, units: s, description: "the run's simulate wall time"}
          trends:
            type: array
            description: "the paper's trends (run-out against each swept parameter) and whether they hold"
            items:
              type: object
              keys:
                parameter: {type: string, description: the parameter}
                expected: {type: string, description: the trend expected}
                holds: {type: boolean, description: whether it holds}
                runouts: {type: string|array|object, description: the run-outs it was judged on}

  render:
    description: The paper's figures, an animation and ParaView series, drawn off-screen (docs/rendering.md).
    files:
      fig05_source_parts.png: {format: png, description: "Fig. 5: the source parts and the profile lines", when: render.figures has fig05}
      fig06_deposit_map.png: {format: png, description: "Figs. 6/8/10: the deposit's plan map", when: render.figures has fig06}
      fig06_deposit_3d.png: {format: png, description: "Figs. 6/8/10: the deposit in 3-D", when: render.figures has fig06}
      fig07_profiles.png: {format: png, description: "Figs. 7/9/11: the profiles before and after", when: render.figures has fig07}
      fig12_positions.png: {format: png, description: "Fig. 12: the parts' positions at render.snapshot_times_s", when: render.figures has fig12}
      fig13_velocity.png: {format: png, description: "Fig. 13: speed contours at those times", when: render.figures has fig13}
      fig14_monitor_velocity.png: {format: png, description: "Fig. 14: the monitoring points' velocity components against time", when: render.figures has fig14}
      fig15_broken_bonds.png: {format: png, description: "Fig. 15: broken parallel bonds against time", when: render.figures has fig15}
      effect_friction_map.png: {format: png, description: "the basal friction applied (simulate's friction_applied.tif) over the hillshade", when: render.figures has effects and simulate.wall_friction_map is given}
      effect_erosion_depth.png: {format: png, description: "the depth eroded by basal entrainment (simulate's erosion_depth.tif) over the hillshade", when: render.figures has effects and basal entrainment is on}
      frames/frame_*.png: {format: png, description: "the animation's frames, one per animated snapshot", when: render.figures has animation}
      animation.mp4: {format: mp4, description: the frames as a video, when: render.mp4 is true and ffmpeg is on PATH}
      paraview/terrain.vtp: {format: vtp, frame: local, description: the wall mesh for ParaView, when: render.figures has paraview}
      paraview/run.pvd: {format: pvd, description: "the particles' time series for ParaView (open this)", when: render.figures has paraview}
      paraview/particles_*.vtp: {format: vtp, frame: local, description: "the particles at one snapshot (radius, part, velocity)", when: render.figures has paraview}
      paraview/bonds.pvd: {format: pvd, description: "the bonds' time series", when: render.figures has paraview and the source has bonds}
      paraview/bonds_*.vtp: {format: vtp, frame: local, description: the intact bonds at one snapshot, when: render.figures has paraview and the source has bonds}
      render.json:
        format: json
        description: what was drawn, how long it took, and notes
        keys:
          figures: {type: object, open: true, description: "per figure (fig05 ... fig15, animation, paraview): its file, seconds and size in pixels"}
          notes: {type: array, description: "what could not be drawn as asked (a snapshot time past the end, no ffmpeg, ...)"}
          speed_scale_m_s: {type: number, units: m/s, description: the speed colour scale's top}
          origin: {type: array, length: 2, units: m, description: "the local frame's origin (crs)"}
          provenance: {type: object, like: provenance, description: the stage's provenance}

  calibrate.ucs:
    when: the config runs it (configs/calibrate-ucs.yaml)
    description: >-
      The paper's Table 2 calibration: a strain-controlled uniaxial compression test of a bonded
      cylinder with the given micro-parameters, and optionally a search for the micro-parameters
      that reproduce the targets.
    files:
      ucs.json:
        format: json
        description: the test's results beside the paper's numerical sample and the laboratory limestone
        keys:
          given:
            type: object
            description: the test with the given micro-parameters
            keys: &ucsresult
              youngs_modulus_pa: {type: number, units: Pa, description: "Young's modulus"}
              poisson_ratio: {type: number, units: "1", description: "Poisson's ratio"}
              ucs_pa: {type: number, units: Pa, description: uniaxial compressive strength (peak stress)}
              strain_at_peak: {type: number, units: "1", description: axial strain at the peak}
              bonds: {type: integer, description: bonds in the sample}
              bonds_broken: {type: integer, description: bonds broken by the end}
              porosity: {type: number, units: "1", description: "the sample's porosity"}
              steps: {type: integer, description: steps run}
              micro_parameters: {type: object, open: true, description: the micro-parameters of the test}
          paper_numerical_sample: {type: object, open: true, description: "the paper's numerical sample (Table 2)"}
          lab_limestone: {type: object, open: true, description: the laboratory limestone (Table 2)}
          iterations: {type: array, description: every test of the search, when: calibrate.ucs.calibrate is true}
          calibrated: {type: object, keys: *ucsresult, description: "the search's last test", when: calibrate.ucs.calibrate is true}
          converged: {type: boolean, description: whether it is within the tolerance, when: calibrate.ucs.calibrate is true}
          provenance: {type: object, like: provenance, description: the stage's provenance}
      curve_given.csv:
        format: csv
        description: the stress-strain curve of the given micro-parameters
        columns:
          axial_strain: {units: "1", description: axial strain}
          axial_stress_pa: {units: Pa, description: axial stress}
          lateral_strain: {units: "1", description: lateral strain}
      calibrated.yaml: {format: yaml, description: "the calibrated micro-parameters as a config section", when: calibrate.ucs.calibrate is true}
