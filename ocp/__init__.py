"""ocp: an optimal-control compiler for constrained mechanical systems.

Pipeline: spec (YAML) -> model (SX) -> DAE -> collocation NLP -> Ipopt -> analysis -> report.
"""
from .frontend.config import Config
from .errors import OcpError, SolveFailed
from .nlp.build import compile_config
from .solver.driver import SolveConfig, load_config, solve
from .solver.result import Result

__all__ = ["Config", "OcpError", "Result", "SolveConfig", "SolveFailed", "compile_config",
           "load_config", "solve"]
__version__ = "0.1.0"
