# What the field gives of the 2008 Wenjiagou rock avalanche, as an observation for
#   rockslide diagnose configs/reduced.yaml --observation configs/observations/wenjiagou-field
# Scalars and statements only (no post-event thickness raster is published); every number and
# its source in docs/wenjiagou-site.md.
runout_m: 4170           # travel along the valley, crown to the field toe (Huang 2010, the paper)
runout_m_sigma: 100      # the reconstruction of the path from the description
fall_height_m: 1360      # crown 2,260 m to toe 900 m
fall_height_m_sigma: 50
# The DAN3D field study's final deposit, grown from 27.5 million m^3 of source by entrainment of
# path material and by bulking: the split is unknown, hence the wide uncertainty.
deposit_volume_m3: 4.9e7
deposit_volume_m3_sigma: 1.0e7
deposit_area_m2: 1.5e6   # the same study's area covered
deposit_area_m2_sigma: 3.0e5
# "Most of the debris travels 420 m towards 266 deg and stops": the last leg starts 420 m before
# the field toe (4,170 - 420 = 3,750 m along the path), at the valley's exit.
mass_beyond:
  - {chainage_m: 3750, fraction_at_least: 0.5}
