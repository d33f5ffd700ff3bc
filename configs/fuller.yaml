problem: ../problems/fuller.yaml
# Node controls: on a chattering optimum one control per interval cannot follow the
# shrinking bang arcs (1.52830e-5 with piecewise-constant controls vs 1.52806e-5).
transcription: {method: radau, intervals: 200, degree: 3, controls: node}
solver:
  ipopt: {obj_scaling_factor: 1.0e5, tol: 1.0e-12}
output: results/fuller
expect:
  cost: 1.528035095e-5
  rtol: 1.0e-4
  source: "derived analytic optimum 2 * 0.01^(5/2) * V(1, 0) (from the closed-form synthesis of Fuller 1963, J. Electronics and Control; mintOC 1.5296058e-5)"
