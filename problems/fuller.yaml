# Fuller's problem (mintOC variant): the optimal control chatters, with infinitely many
# switches accumulating geometrically into a singular arc x = 0, w = 1/2.
# mintOC publishes 1.5296058e-5 (numerical); derived analytic optimum
# J* = 2 * 0.01^(5/2) * V(1, 0) = 1.528035095e-5 (from the closed-form synthesis of Fuller 1963).
name: fuller
source: mintOC, Fuller's problem; analytic value from Fuller's synthesis (Fuller 1963)
states:
  x0: {initial: 0.01, final: 0.01}
  x1: {initial: 0, final: 0}
controls:
  w: {bounds: [0, 1], guess: 0.5}
dynamics:
  x0: x1
  x1: "1 - 2*w"
time: {final: 1}
objective: {running: "x0^2"}
