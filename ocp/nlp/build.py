"""Config -> Model -> DAE -> collocation NLP: the pipeline up to Ipopt, timed, with the size
check before anything large is built."""
from __future__ import annotations

import time
from dataclasses import dataclass

from ..dae.index1 import build_dae
from ..frontend.config import Config
from ..model.compile import Model, compile_model
from ..transcription.collocation import scheme
from ..transcription.direct import NLP, resolve_controls, transcribe
from .limits import check_config


@dataclass(frozen=True)
class Compiled:
    """Every artefact of the pipeline up to the NLP, with the time it took to build."""
    config: Config
    model: Model
    nlp: NLP
    build_time_s: float


def compile_config(config: Config, mesh=None, dae=None) -> Compiled:
    """YAML spec -> Model -> DAE -> collocation NLP (timed); ``mesh`` (node fractions)
    replaces the uniform mesh, ``dae`` reuses an already built model and DAE."""
    start = time.perf_counter()
    if dae is None:
        dae = build_dae(compile_model(config.problem), config.constraints)
    model = dae.model
    tr = config.transcription
    sc, controls = scheme(tr.method, tr.degree), resolve_controls(dae, tr.controls)
    check_config(config, dae, sc, controls, tr.intervals if mesh is None else len(mesh) - 1)
    nlp = transcribe(dae, sc, tr.intervals, controls, mesh=mesh)
    return Compiled(config, model, nlp, time.perf_counter() - start)
