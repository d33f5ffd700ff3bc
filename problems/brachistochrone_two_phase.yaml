# Brachistochrone in two phases: problems/brachistochrone.yaml (the dymos statement: x(0) = 0,
# y(0) = 10 -> x = 10, y = 5) split at a free interior time t1 into `upper` and `lower`, where
# the bead passes x = 5 (which fixes t1; the cycloid passes x = 5 once). The states are shared by
# name and continuous at t1 (continuity: all, the default), so the optimum is the single-phase
# one. Known answer (cycloid, analytic; also in the dymos
# documentation): tf = 1.801603122453 s; theta(t) = 0.5 sqrt(g/R) t, R = 2.585999608433.
name: brachistochrone_two_phase
source: dymos documentation, brachistochrone example; exact cycloid solution
parameters: {g: 9.80665}
# defaults every phase inherits
states:
  x: {unit: m}
  y: {unit: m}
  v: {unit: m/s}
controls:
  theta: {bounds: ["0.01*pi/180", "179.9*pi/180"], unit: rad}
dynamics:
  x: "v*sin(theta)"
  y: "-v*cos(theta)"
  v: "g*cos(theta)"
time: {initial: 0}
phases:
  upper:
    states:
      x: {initial: 0, final: 5, guess: [0, 5]}
      y: {initial: 10, guess: [10, 7.5]}
      v: {initial: 0, guess: [0, 7]}
    controls:
      theta: {guess: [0.1, 0.9]}
    time: {final: free, bounds: [0.1, 5], guess: 1}     # t1, when x = 5
  lower:
    states:
      x: {final: 10, guess: [5, 10]}
      y: {final: 5, guess: [7.5, 5]}
      v: {guess: [7, 10]}
    controls:
      theta: {guess: [0.9, 1.7]}
    time: {final: free, bounds: [0.5, 10], guess: 2}    # tf, absolute
objective: {terminal: tf}
