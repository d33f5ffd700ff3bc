"""Model: every expression compiled to CasADi SX; the Lagrangian terms of a mechanism (M, Christoffel symbols, grad V, Phi, Jc, B) from energies or from bodies and joints."""
