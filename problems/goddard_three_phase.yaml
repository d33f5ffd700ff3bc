# Goddard rocket in three phases (full thrust, singular arc, coast): maximise the final altitude
# of a vertically ascending rocket in an exponential atmosphere, constant gravity, flat Earth.
# Source: the YAPSS example stevenrhall/yapss, src/yapss/examples/goddard_problem_3_phase.py
# (constants and bounds as there), whose test tests/examples/test_goddard_problem_3_phase.py
# asserts J = h(tf) = 18550.8718638 ft (rel 1e-8; tests/api/...: 18550.871863824515). The
# statement is Betts (2010), Practical Methods for Optimal Control and Estimation Using
# Nonlinear Programming, 2nd ed., SIAM, Problem 4.9 as YAPSS cites it (Tm = 2 m0 g), the singular
# arc after Bryson & Ho (1975), Applied Optimal Control, Sec. 8.3.
# Units: h in ft, v in ft/s, m in slug, T in lbf, t in s.
#   h' = v,  v' = (T - D)/m - g,  m' = -T/c,  D = sigma v^2 exp(-h/hs)
#   boost:    T = Tm                      (the upper bound)
#   singular: T free in [0.01 Tm, 0.99 Tm] with the singular surface m g - (1 + v/c) D = 0
#             (S = lam_v/m - lam_m/c = 0, S' = 0 and H = 0 eliminate the costates; D_v v = 2 D)
#   coast:    T = 0                       (the lower bound), m(tf) = mf
# h(0) = 0, v(0) = 0, m(0) = m0 = 3; 0 <= h <= 20000, 0 <= v <= 10000, mf = 1 <= m <= m0.
# YAPSS fixes T by equal bounds in boost and coast; here T is no variable there (a definition).
# Phase ends (Betts 2010, Example 10.47 gdrd07): t1 = 13.751270, t2 = 21.987363, tf = 42.887912 s.
name: goddard_three_phase
source: "YAPSS example goddard_problem_3_phase (stevenrhall/yapss); Betts (2010) Example 4.9; Bryson & Ho (1975) Sec. 8.3"
parameters:
  Tm: 193.044                       # lbf, 2 m0 g
  g: 32.174                         # ft/s^2
  sigma: 5.49153484923381010e-05    # slug/ft, 0.5 rho0 S CD
  c: 1580.9425279876559             # ft/s, exhaust velocity
  hs: 23800                         # ft, scale height
  m0: 3                             # slug
  mf: 1                             # slug
definitions:
  D: "sigma*v^2*exp(-h/hs)"
states:                             # defaults every phase inherits
  h: {bounds: [0, 20000], unit: ft}
  v: {bounds: [0, 10000], unit: ft/s}
  m: {bounds: [mf, m0], unit: slug}
controls:
  T: {bounds: ["0.01*Tm", "0.99*Tm"], unit: lbf}
dynamics:
  h: v
  v: "(T - D)/m - g"
  m: "-T/c"
time: {initial: 0}
phases:
  boost:                            # full thrust: T is the constant Tm, not a variable
    controls: {T: null}
    definitions: {T: Tm}
    states:
      h: {initial: 0, guess: [0, 6000]}
      v: {initial: 0, guess: [0, 900]}
      m: {initial: m0, guess: [3, 2.3]}
    time: {final: free, bounds: [1, 40], guess: 13}
  singular:                         # on the singular surface
    states:
      h: {guess: [6000, 12000]}
      v: {guess: [900, 700]}
      m: {guess: [2.3, 1]}
    controls:
      T: {guess: "0.5*Tm"}
    path_constraints:
      singular_surface: "m*g - (1 + v/c)*D == 0"
    time: {final: free, bounds: [2, 60], guess: 22}
  coast:                            # engine off
    controls: {T: null}
    definitions: {T: 0}
    states:
      h: {guess: [12000, 18550]}
      v: {guess: [700, 0]}
      m: {final: mf, guess: 1}
    time: {final: free, bounds: [5, 100], guess: 42}
objective: {sense: maximize, terminal: "last.final.h"}   # continuity: all (h, v, m)
