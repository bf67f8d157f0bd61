# The Table 2 calibration: a 4 m x 2 m cylinder of about 2,145 bonded spheres compressed between
# platens under strain control; reports E, nu and UCS with Table 1's micro-parameters, then
# searches micro-parameters that reproduce the lab limestone (71.70 GPa, 0.21, 168 MPa) within 5 %
# and writes them as a config fragment (calibrated.yaml).
# Run with:  rockslide run configs/calibrate-ucs.yaml   (several minutes on 2 cores)
run: calibrate-ucs
threads: 2
stages: [calibrate.ucs]
