# The Goddard rocket in three phases, COPS 3.0 statement and units
# (problems/goddard_three_phase_cops.yaml; single phase: configs/goddard.yaml).
# COPS 3.0 publishes h(tf) = 1.01283 (nh = 400). The three-phase optimum is 1.0128369 (the same
# to 1e-9 on Radau degree 3..7 meshes), 6.8e-6 above COPS's discrete figure, hence rtol 1e-5.
# Radau degree 5, node controls (see configs/goddard_three_phase.yaml), 10 intervals in boost and
# singular, 30 in coast, where lam_h changes on the drag's time scale 1/(Hc v) ~ 0.015 at its
# start (with 10 the costate-equation check reads 2.4e-2 there; with 30, 3e-3).
# Phase ends t1 = 0.0235097, t2 = 0.0726707, tf = 0.19886; ~58 Ipopt iterations.
problem: ../problems/goddard_three_phase_cops.yaml
transcription: {method: radau, degree: 5, intervals: 10, controls: node, phases: {coast: {intervals: 30}}}
output: results/goddard_three_phase_cops
expect:
  cost: 1.01283
  rtol: 1.0e-5
  source: "COPS 3.0 (Dolan, More & Munson 2004), Goddard rocket, h(tf) = 1.01283 at nh = 400"
