"""DAE: the constrained Euler-Lagrange equations reduced to an explicit ODE with invariants."""
