# Double stance -> single stance (problems/stance_to_single.yaml, issue 13): both ankles pinned,
# then the rear ankle released at a free time t1, the torso carried over the front foot and the
# rear foot lifted 0.1 m, at rest at tf = 1 s, least integral of squared joint torques.
# Radau degree 3, 20 intervals in double stance (~0.38 s) and 30 in single stance (~0.62 s).
problem: ../problems/stance_to_single.yaml
transcription:
  method: radau
  intervals: 20
  degree: 3
  phases:
    single: {intervals: 30}
constraints: {method: baumgarte, alpha: 5, beta: 5, enforce: all}
output: results/stance_to_single
expect:
  cost: 722.6471
  rtol: 1.0e-5
  source: >-
    recorded (this project): Radau 3 x 20/30 722.647101 (t1 = 0.375270 s, 71 iterations);
    40/60 intervals 722.640846, Radau 5 x 20/30 722.638330 (the knee stops' boundary arcs
    limit the order)
