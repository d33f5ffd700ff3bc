# The brachistochrone split at x = 5 into two phases (problems/brachistochrone_two_phase.yaml):
# the same optimum as the single-phase problem, tf = 1.801603122453 s (cycloid, analytic; the
# dymos brachistochrone example). Hermite-Simpson, 20 intervals per phase: 1.8016031425
# (rel. error 1.1e-8, the single-phase config's mesh error at 40 intervals in all).
problem: ../problems/brachistochrone_two_phase.yaml
transcription: {method: hermite-simpson, intervals: 20}
output: results/brachistochrone_two_phase
expect:
  cost: 1.801603122453
  rtol: 1.0e-7
  source: "cycloid, analytic (Bernoulli 1696); dymos brachistochrone example"
