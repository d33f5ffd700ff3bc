problem: ../problems/golf_swing_muscles.yaml
transcription: {method: hermite-simpson, intervals: 120, controls: piecewise-constant}
constraints: {method: baumgarte, alpha: 20, beta: 20, enforce: all}
output: results/golf_swing_muscles
expect:
  cost: 63.91626227
  rtol: 1.0e-4
  source: >-
    recorded from this project (clubhead speed minus the 1e-3 effort term, m/s, 120
    intervals; 60 gave 63.895286 with the costate-equation residual at 1.5e-2, above its 1e-2
    tolerance); above golf_swing's 61.654 because the bi-articular pair adds up to 24 N m at
    the right shoulder and elbow
