# The dymos two-burn orbit raise (problems/finite_burn_orbit_raise.yaml): burn, coast, burn from
# r = 1 to r = 3 DU. dymos asserts deltav(tf) = 0.3995 with rtol 2e-3 (OpenMDAO/dymos,
# dymos/examples/finite_burn_orbit_raise/test/test_ex_two_burn_orbit_raise.py).
# Radau degree 3 (dymos uses Radau, 20 segments, order 3, or Gauss-Lobatto), a mesh per phase
# sized to the phase's length (burn1 ~2.23 TU, coast ~7.38 TU, burn2 ~1.27 TU):
# 0.3994878362 in 24 Ipopt iterations; the mesh limit, 0.39948783 (Radau 80 x 4 0.3994878273,
# Hermite-Simpson 80 0.3994878243), is 3.1e-5 below dymos's rounded 0.3995.
problem: ../problems/finite_burn_orbit_raise.yaml
transcription:
  method: radau
  degree: 3
  intervals: 20
  phases:
    coast: {intervals: 30}
    burn2: {intervals: 10}
output: results/finite_burn_orbit_raise
expect:
  cost: 0.3995
  rtol: 2.0e-3
  source: "OpenMDAO/dymos dymos/examples/finite_burn_orbit_raise/test/test_ex_two_burn_orbit_raise.py (assert_near_equal(deltav[-1], 0.3995, tolerance=2.0E-3))"
