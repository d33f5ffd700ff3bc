# Two-burn (finite-burn) orbit raise: burn, coast, burn, from the circular orbit r = 1 DU to the
# circular orbit r = 3 DU with the least delta-v. The dymos example, in its canonical units
# (DU = Earth radius, TU = 2 pi sqrt(DU^3/mu), so mu = 1):
#   OpenMDAO/dymos, dymos/examples/finite_burn_orbit_raise/finite_burn_eom.py (the ODE) and
#   dymos/examples/finite_burn_orbit_raise/test/test_ex_two_burn_orbit_raise.py (the phases,
#   bounds, linkages, objective; asserts deltav(tf) = 0.3995 with rtol 2e-3, the only number the
#   dymos tests assert; test_doc_finite_burn_orbit_raise.py and
#   test_two_burn_orbit_raise_linkages.py assert the same 0.3995, rtol 2e-3).
# Based on Enright & Conway (1991) (dymos docs, two_burn_orbit_raise).
#
# ODE (finite_burn_eom.py):
#   r' = vr, theta' = vt/r, vr' = vt^2/r - 1/r^2 + accel sin(u1), vt' = -vr vt/r + accel cos(u1),
#   accel' = accel^2/c (thrust acceleration of a constant-thrust engine losing mass), deltav' = accel;
#   u1 the thrust angle above the local horizontal, c = 1.5 DU/TU the exhaust velocity.
# Phases (test_ex_two_burn_orbit_raise.py, non-connected variant):
#   burn1: t0 = 0, duration in [0.5, 10]; r = 1, theta = 0, vr = 0, vt = 1, accel = 0.1,
#          deltav = 0 at t0; u1 in [-30, 30] deg.
#   coast: start in [0.5, 20], duration in [0.5, 50]; accel fixed at 0 and u1 = 0 in dymos
#          (no thrust), written here as a phase without accel and without a control: the
#          top-level plant, which the burns extend.
#   burn2: start in [0.5, 50], duration in [0.5, 10]; r = 3, vr = 0, vt = sqrt(1/3) at tf;
#          u1 in [-180, 180] deg.
#   Linkages: time, r, theta, vr, vt, deltav continuous burn1 -> coast -> burn2 (here continuity:
#   all, the states each pair shares); accel burn1.final == burn2.initial (skips the coast).
#   Objective: minimise deltav at the end of burn2 (dymos: 0.3995, rtol 2e-3).
# Guesses: dymos's (burn1 2.25 TU, coast to 5.25, burn2 to 7.0, the same straight lines).
name: finite_burn_orbit_raise
source: "OpenMDAO/dymos dymos/examples/finite_burn_orbit_raise/test/test_ex_two_burn_orbit_raise.py (deltav 0.3995, rtol 2e-3) and finite_burn_eom.py; Enright & Conway (1991)"
parameters:
  c: 1.5            # exhaust velocity, DU/TU (traj parameter c, test_ex_two_burn_orbit_raise.py)
  r_target: 3.0     # final radius, DU (r_target=3.0)
  deg: "pi/180"
# defaults every phase inherits: the coast's plant (Kepler, no thrust); the burns add the
# thrust acceleration accel (a state) and the thrust angle u1 (a control) and their own dynamics
states:
  r: {unit: DU}
  theta: {unit: rad}
  vr: {unit: DU/TU}
  vt: {unit: DU/TU}
  deltav: {unit: DU/TU}
dynamics:
  r: vr
  theta: "vt/r"
  vr: "vt^2/r - 1/r^2"
  vt: "-vr*vt/r"
  deltav: "0"
time: {initial: 0, unit: TU}
phases:
  burn1:
    states:
      r: {initial: 1, guess: [1, 1.5]}
      theta: {initial: 0, guess: [0, 1.7]}
      vr: {initial: 0, guess: [0, 0]}
      vt: {initial: 1, guess: [1, 1]}
      accel: {initial: 0.1, guess: [0.1, 0], unit: DU/TU^2}
      deltav: {initial: 0, guess: [0, 0.1]}
    controls:
      u1: {bounds: ["-30*deg", "30*deg"], guess: ["-3.5*deg", "13*deg"], unit: rad,
           description: thrust angle above the local horizontal}
    dynamics: &thrust         # finite_burn_eom.py
      vr: "vt^2/r - 1/r^2 + accel*sin(u1)"
      vt: "-vr*vt/r + accel*cos(u1)"
      accel: "accel^2/c"
      deltav: accel
    time: {final: free, bounds: [0.5, 10], guess: 2.25}
  coast:
    states:
      r: {guess: [1.3, 1.5]}
      theta: {guess: [2.1767, 1.7]}
      vr: {guess: [0.3285, 0]}
      vt: {guess: [0.97, 1]}
    time: {final: free, bounds: [1.0, 70], guess: 5.25}  # implied by the linkages below
  burn2:
    states:
      r: {final: r_target, guess: [1, r_target]}
      theta: {guess: [0, 4.0]}
      vr: {final: 0, guess: [0, 0]}
      vt: {final: "sqrt(1/r_target)", guess: [1, "sqrt(1/r_target)"]}
      accel: {guess: [0.1, 0], unit: DU/TU^2}
      deltav: {guess: [0.1, 0.2]}
    controls:
      u1: {bounds: ["-180*deg", "180*deg"], guess: 0, unit: rad,
           description: thrust angle above the local horizontal}
    dynamics: *thrust
    time: {final: free, bounds: [1.5, 60], guess: 7.0}   # implied by the linkages below
linkages:
  - "burn1.final.accel == burn2.initial.accel"      # link_phases(['burn1', 'burn2'], ['accel'])
  - "0.5 <= coast.t0 <= 20"                         # coast initial_bounds (0.5, 20)
  - "0.5 <= coast.tf - coast.t0 <= 50"              # coast duration_bounds (.5, 50)
  - "0.5 <= burn2.t0 <= 50"                         # burn2 initial_bounds (0.5, 50)
  - "0.5 <= burn2.tf - burn2.t0 <= 10"              # burn2 duration_bounds (.5, 10)
objective: {terminal: "burn2.final.deltav"}
