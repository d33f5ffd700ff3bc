"""Solve: Ipopt with progress and signals, warm starts, mesh and structure refinement."""
