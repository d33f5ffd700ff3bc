problem: ../problems/golf_swing.yaml
# Piecewise-constant torques (the optimum is bang-bang in places) and 120 intervals keep the
# loop-closure drift between the nodes below 1e-6 m.
transcription: {method: hermite-simpson, intervals: 120, controls: piecewise-constant}
constraints: {method: baumgarte, alpha: 20, beta: 20, enforce: all}
# Scaling the states, torques and defects from their bounds cuts Ipopt's iterations here
# (95 -> 72 at 120 intervals; with node controls 154 -> 71 at 50, 174 -> 104 at 200).
solver: {scaling: bounds}
output: results/golf_swing
expect:
  cost: 61.6537
  rtol: 1.0e-4
  source: >-
    recorded from this project (clubhead speed in m/s); node-control meshes converge to
    61.661 (Hermite-Simpson 150, Radau 40 x 7); the cited sources report 52.8 m/s for a
    two-rod model (Chiang 2016) and about 50-51 m/s for tour players
