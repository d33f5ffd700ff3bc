problem: ../problems/cart_pole.yaml
transcription: {method: hermite-simpson, intervals: 50}
output: results/cart_pole
expect:
  cost: 58.80767
  rtol: 1.0e-3
  source: "local minimum from the straight-line guess (recorded by this project, re-solved with Radau)"
