# The Goddard rocket in three phases, YAPSS / Betts statement (problems/goddard_three_phase.yaml).
# Known answer: h(tf) = 18550.8718638 ft, the value the YAPSS test asserts (rel 1e-8;
# stevenrhall/yapss tests/examples/test_goddard_problem_3_phase.py), Betts (2010) Ex. 4.9/10.47;
# phase ends t1 = 13.751270, t2 = 21.987363, tf = 42.887912 s (Betts Example 10.47).
# Radau degree 5, 10 intervals a phase, node controls (the singular phase's path equality holds at
# every collocation point, so T needs a value at each: piecewise-constant would over-determine it):
# 18550.87186382 in 18 Ipopt iterations (rel. error ~2e-14); t1 = 13.7512702, t2 = 21.9873626.
# Radau 3 / 10 intervals: rel. error 1.2e-8; Hermite-Simpson 40 intervals: 5.7e-9.
problem: ../problems/goddard_three_phase.yaml
transcription: {method: radau, degree: 5, intervals: 10, controls: node}
output: results/goddard_three_phase
expect:
  cost: 18550.8718638
  rtol: 1.0e-8
  source: "YAPSS example goddard_problem_3_phase (stevenrhall/yapss, tests/examples/test_goddard_problem_3_phase.py: 18550.8718638, rel 1e-8); Betts (2010) Example 4.9"
