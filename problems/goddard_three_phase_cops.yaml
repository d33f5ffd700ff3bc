# Goddard rocket, COPS 3.0 statement and units (problems/goddard.yaml), in three phases: full
# thrust, singular arc, coast. The same problem as the single-phase goddard.yaml, with the
# structure its solution shows (arcs of T: upper, singular, lower) made explicit.
# Source: Dolan, More & Munson (2004), Benchmarking optimization software with COPS 3.0,
# ANL/MCS-TM-273, Sec. 10 (Goddard rocket). Published h(tf) = 1.01283 (nh = 400).
# Units: h in Earth radii (h0 = 1), v, m, t scaled by g0 = 1, m0 = 1.
#   h' = v,  v' = (T - D)/m - g,  m' = -T/c,  D = Dc v^2 exp(-Hc (h - h0)/h0),  g = g0 (h0/h)^2
#   boost:    T = Tmax
#   singular: T free in [0, Tmax] on the singular surface m g - (1 + v/c) D = 0 (S = 0, S' = 0
#             and H = 0 eliminate the costates; v D_v = 2 D; g(h) enters H only through
#             lam_v g, so the surface is the constant-gravity one with g = g(h))
#   coast:    T = 0, m(tf) = mf
# h >= h0, v >= 0 (COPS) are inactive in the solution but nearly active at boost's start (h = h0,
# v = 0) and coast's end (v -> 0): there Ipopt's barrier multipliers of the bounds enter the
# costates (the costate-equation check read 2.4e-2 in boost) and slow it (142 iterations against
# 53), so those phases drop them; the coast drops m >= mf too (m' = 0 there, m = mf).
# The boost's end time is bounded by 0.05 < burnout (0.4 c/Tmax = 0.0571): with 0.1 Ipopt found
# the infeasible point where the boost burns all the fuel and the singular phase has length 0.
# Guesses: the single-phase solution (configs/goddard.yaml) at its switching times.
# Known answer: COPS 1.01283; this three-phase optimum 1.0128369 (configs/goddard_three_phase_cops.yaml).
name: goddard_three_phase_cops
source: "Dolan, More, Munson (2004) COPS 3.0, Goddard rocket, in three phases (singular surface: Bryson & Ho 1975, Sec. 8.3)"
parameters: {h0: 1, v0: 0, m0: 1, g0: 1, Tc: 3.5, Hc: 500, Vc: 620, Mc: 0.6,
             c: "0.5*sqrt(g0*h0)", mf: "Mc*m0", Dc: "0.5*Vc*m0/g0", Tmax: "Tc*g0*m0"}
definitions:
  D: "Dc*v^2*exp(-Hc*(h - h0)/h0)"
  g: "g0*(h0/h)^2"
states:
  h: {bounds: [h0, null]}
  v: {bounds: [0, null]}
  m: {bounds: [mf, m0]}
controls:
  T: {bounds: [0, Tmax]}
dynamics:
  h: v
  v: "(T - D)/m - g"
  m: "-T/c"
time: {initial: 0}
phases:
  boost:
    controls: {T: null}
    definitions: {T: Tmax}
    states:
      h: {initial: h0, bounds: [null, null], guess: [1, 1.00066]}
      v: {initial: v0, bounds: [null, null], guess: [0, 0.057]}
      m: {initial: m0, guess: [1, 0.84]}
    time: {final: free, bounds: [0.005, 0.05], guess: 0.023}     # t1 < burnout
  singular:
    states:
      h: {guess: [1.00066, 1.005]}
      v: {guess: [0.057, 0.132]}
      m: {guess: [0.84, 0.6]}
    controls:
      T: {guess: "0.5*Tmax"}
    path_constraints:
      singular_surface: "m*g - (1 + v/c)*D == 0"
    time: {final: free, bounds: [0.01, 0.3], guess: 0.073}
  coast:
    controls: {T: null}
    definitions: {T: 0}
    states:
      h: {guess: [1.005, 1.0128]}
      v: {bounds: [null, null], guess: [0.132, 0]}
      m: {final: mf, bounds: [null, null], guess: 0.6}   # m' = 0: m = mf, the bound redundant
    time: {final: free, bounds: [0.05, 1.0], guess: 0.2}
objective: {sense: maximize, terminal: "last.final.h"}
