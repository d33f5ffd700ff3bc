# The golf swing with its backswing (problems/golf_swing_phases.yaml, issue 13): address at
# rest -> top at rest (free t1, shaft past vertical) -> impact at tf = 1.2 s, maximising
# the clubhead speed. The shipped single-phase mesh (Hermite-Simpson, piecewise-constant
# torques, 120 intervals over a 0.3 s downswing) in the downswing; 60 in the backswing.
problem: ../problems/golf_swing_phases.yaml
transcription:
  method: hermite-simpson
  intervals: 120
  controls: piecewise-constant
  phases:
    back: {intervals: 60}
constraints: {method: baumgarte, alpha: 20, beta: 20, enforce: all}
solver: {scaling: bounds}
output: results/golf_swing_phases
expect:
  cost: 76.4606
  rtol: 1.0e-5
  source: >-
    recorded (this project): 76.460632 m/s clubhead speed, top of the backswing at
    t1 = 0.68983 s (downswing 0.51017 s), 143 Ipopt iterations; above the single-phase
    61.6537 m/s because the top pose is free and the downswing lasts 0.51 s, not 0.3 s
