"""Analysis: checks of a solution, constraint forces, costates, the Pontryagin certificate, arcs, geometry."""
