"""solver.ipopt through an allow-list (ocp.options), and finite, ranged config numbers
(issue 12, findings 2 and 8)."""
from __future__ import annotations

import json
import subprocess
import sys

import jsonschema
import pytest

import ocp
from ocp.frontend import options
from ocp.errors import OcpError
from ocp.nlp.scaling import make_scaling
from ocp.nlp.build import compile_config
from ocp.solver.ipopt import ipopt_options, make_solver
from ocp.solver.driver import solve
from ocp.output.serialise import summary

from conftest import ROOT

HAGER = str(ROOT / "configs" / "hager.yaml")
SMALL = ("--set", "transcription.intervals=8", "--set", "solver.codegen=off")


def _cli(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "ocp", "solve", HAGER, *SMALL, "--quiet",
                           *args], capture_output=True, text=True, timeout=300, cwd=cwd)


def _config(tmp_path, body: str):
    """Load a config whose line 1 names hager's problem and whose lines 2.. are ``body``."""
    path = tmp_path / "c.yaml"
    path.write_text(f"problem: {ROOT / 'problems' / 'hager.yaml'}\n{body}")
    return ocp.load_config(path, ["transcription.intervals=8", "solver.codegen=off"])


def test_output_file_is_refused_and_the_target_untouched(tmp_path):
    """--set solver.ipopt.output_file=PATH used to truncate PATH: now exit 2 with one line
    naming solver.ipopt.output_file, no traceback, the existing file keeps its bytes and a
    new path is not created."""
    victim, fresh = tmp_path / "precious.txt", tmp_path / "new.txt"
    victim.write_text("keep me\n")
    for target in (victim, fresh):
        r = _cli("--set", f"solver.ipopt.output_file={target}", "--out", str(tmp_path / "o"))
        assert r.returncode == 2, r.stderr
        assert "solver.ipopt.output_file" in r.stderr and "refused" in r.stderr
        assert "Traceback" not in r.stderr and len(r.stderr.strip().splitlines()) == 1
    assert victim.read_text() == "keep me\n" and not fresh.exists()
    assert not (tmp_path / "o").exists()


def test_option_file_name_is_refused_without_reading_the_file(tmp_path):
    """option_file_name=PATH used to read PATH and echo its first token in Ipopt's error:
    now exit 2 naming the key, and the file's content appears nowhere in the output."""
    secret = tmp_path / "secret"
    secret.write_text("TOKEN_4f1b 1\n")
    r = _cli("--set", f"solver.ipopt.option_file_name={secret}", "--out", str(tmp_path / "o"))
    assert r.returncode == 2 and "solver.ipopt.option_file_name" in r.stderr
    assert "TOKEN_4f1b" not in r.stderr + r.stdout and "Traceback" not in r.stderr


def test_ipopt_opt_in_the_working_directory_is_ignored(tmp_path):
    """An ipopt.opt in the working directory was obeyed silently. With one that would stop
    Ipopt at once (max_iter 1, max_cpu_time 1e-9) and open a log file, the solve run from
    that directory is still optimal with the iteration count of a clean run, no log file
    appears, and summary.json records option_file_name ''."""
    clean = _cli("--out", str(tmp_path / "clean"))
    assert clean.returncode == 0, clean.stderr
    work = tmp_path / "work"
    work.mkdir()
    (work / "ipopt.opt").write_text("max_iter 1\nmax_cpu_time 1e-9\noutput_file opt_read.txt\n")
    r = _cli("--out", str(tmp_path / "dirty"), cwd=work)
    assert r.returncode == 0, r.stderr
    s = json.loads((tmp_path / "dirty" / "summary.json").read_text())
    s0 = json.loads((tmp_path / "clean" / "summary.json").read_text())
    assert s["status"] == "optimal" and s["iterations"] == s0["iterations"]
    assert not (work / "opt_read.txt").exists()
    assert s["ipopt_options"]["option_file_name"] == ""


@pytest.mark.parametrize("body, line, key, words", [
    ("solver:\n  ipopt:\n    max_iter: 2147483648\n", 4, "solver.ipopt.max_iter", "at most"),
    ("solver:\n  ipopt: {max_iter: -1}\n", 3, "solver.ipopt.max_iter", "at least 0"),
    ("solver:\n  ipopt: {max_iter: 2.5}\n", 3, "solver.ipopt.max_iter", "integer"),
    ("solver:\n  ipopt:\n    tol: .nan\n", 4, "solver.ipopt.tol", "finite"),
    ("solver:\n  ipopt:\n    tol: -1.0e-8\n", 4, "solver.ipopt.tol", "positive"),
    ("solver:\n  ipopt:\n    tol: 0\n", 4, "solver.ipopt.tol", "positive"),
    ("solver:\n  ipopt:\n    max_wall_time: .inf\n", 4, "solver.ipopt.max_wall_time", "finite"),
    ("solver:\n  ipopt:\n    bound_frac: 0.7\n", 4, "solver.ipopt.bound_frac", "at most 0.5"),
    ("solver:\n  ipopt:\n    obj_scaling_factor: -1\n", 4, "obj_scaling_factor", "positive"),
    ("solver:\n  ipopt:\n    mu_strategy: true\n", 4, "solver.ipopt.mu_strategy", "string"),
    ("solver:\n  ipopt:\n    mu_strategy: adaptiv\n", 4, "mu_strategy", "'adaptive'"),
    ("solver:\n  ipopt:\n    tol: abc\n", 4, "solver.ipopt.tol", "expected a number"),
    ("solver:\n  max_wall_time: .nan\n", 3, "solver.max_wall_time", "finite"),
    ("solver:\n  max_wall_time: -5\n", 3, "solver.max_wall_time", "positive"),
    ("solver:\n  max_wall_time: .inf\n", 3, "solver.max_wall_time", "finite"),
    ("expect:\n  cost: 1\n  rtol: .nan\n", 4, "expect.rtol", "finite"),
    ("expect:\n  cost: 1\n  rtol: -1.0e-4\n", 4, "expect.rtol", "at least 0"),
    ("expect:\n  cost: 1\n  atol: -1\n", 4, "expect.atol", "at least 0"),
    ("expect:\n  cost: .nan\n", 3, "expect.cost", "finite"),
    ("mesh_refinement:\n  tolerance: .nan\n", 3, "mesh_refinement.tolerance", "finite"),
    ("mesh_refinement:\n  tolerance: 0\n", 3, "mesh_refinement.tolerance", "positive"),
    ("constraints:\n  alpha: .inf\n", 3, "constraints.alpha", "finite"),
    ("constraints:\n  beta: .nan\n", 3, "constraints.beta", "finite"),
])
def test_bad_numbers_give_located_errors(tmp_path, body, line, key, words):
    """NaN, infinite, negative, out-of-range and mistyped values (max_iter 2**31 used to
    wrap and stop at once; NaN tol and negative max_wall_time were accepted) are refused
    with one line naming the file, the line and the key."""
    with pytest.raises(OcpError) as exc:
        _config(tmp_path, body)
    msg = str(exc.value)
    assert f"c.yaml:{line}:" in msg and key in msg and words in msg, msg
    assert "\n" not in msg


def test_overrides_are_validated_like_the_file(tmp_path):
    """--set solver.ipopt.max_iter=2147483648 and --set solver.ipopt.tol=.nan go through the
    same checks as the file: OcpError naming the key."""
    for item, word in (("solver.ipopt.max_iter=2147483648", "at most"),
                       ("solver.ipopt.tol=.nan", "finite"), ("expect.rtol=-1", "at least")):
        with pytest.raises(OcpError, match=word) as exc:
            ocp.load_config(HAGER, [item])
        assert exc.value.key == item.split("=")[0]


@pytest.mark.parametrize("name", sorted(options.REFUSED))
def test_refused_options_say_why(tmp_path, name):
    """Every refused option (files, libraries, manual printing, false claims about the NLP)
    is an error naming solver.ipopt.<name> with the word 'refused', whatever its value."""
    with pytest.raises(OcpError, match="refused") as exc:
        _config(tmp_path, f"solver:\n  ipopt: {{{name}: x}}\n")
    assert exc.value.key == f"solver.ipopt.{name}"


def test_unknown_and_hsl_options_are_explained(tmp_path):
    """A misspelt option gets a did-you-mean; an HSL option says the build lacks that
    solver; Ipopt's hidden 'sb' (set by ocp) is not a config option."""
    with pytest.raises(OcpError, match="did you mean 'acceptable_tol'"):
        _config(tmp_path, "solver:\n  ipopt: {acceptible_tol: 1.0e-6}\n")
    with pytest.raises(OcpError, match="mumps and spral"):
        _config(tmp_path, "solver:\n  ipopt: {ma27_pivtol: 1.0e-6}\n")
    with pytest.raises(OcpError, match="unknown"):
        _config(tmp_path, "solver:\n  ipopt: {sb: yes}\n")


def test_valid_options_reach_ipopt_and_are_recorded(tmp_path, monkeypatch):
    """Allowed options pass (YAML booleans become yes/no) and the record make_solver returns,
    result.timing['ipopt_options'], holds exactly what Ipopt was given: project defaults,
    the config's options, option_file_name '' and, for a warm start, its additions."""
    monkeypatch.chdir(ROOT)
    cfg = ocp.load_config(HAGER, [*SMALL[1::2], "solver.max_wall_time=60",
                                  "solver.ipopt.mu_strategy=adaptive", "solver.ipopt.max_iter=200",
                                  "solver.ipopt.honor_original_bounds=yes"])   # a YAML boolean
    assert cfg.ipopt == {"mu_strategy": "adaptive", "honor_original_bounds": "yes",
                         "max_iter": 200}
    r = cfg.solve(quiet=True)
    assert r.success
    eff = r.timing["ipopt_options"]
    assert eff == {"max_iter": 200, "max_wall_time": 60.0, "mu_strategy": "adaptive",
                   "honor_original_bounds": "yes", "mumps_pivtol": 1e-4, "tol": 1e-8,
                   "sb": "yes", "print_level": 0, "option_file_name": ""}
    assert summary(r)["ipopt_options"] == eff
    out = tmp_path / "res"
    assert _cli("--out", str(out)).returncode == 0
    warm = solve(cfg, quiet=True, warm_start_from=out)   # the same NLP: primal-dual start
    assert warm.warm_start == "same mesh"
    assert warm.timing["ipopt_options"]["warm_start_init_point"] == "yes"
    assert warm.timing["ipopt_options"]["mu_strategy"] == "adaptive"


def test_log_options_is_the_only_way_to_a_log_file(tmp_path, monkeypatch):
    """log_options(path) gives output_file and file_print_level; ipopt_options(..., log=path)
    makes Ipopt write its log there (the only place output_file is set) and the record says so."""
    monkeypatch.chdir(ROOT)
    log = tmp_path / "ipopt.log"
    assert options.log_options(log) == {"output_file": str(log), "file_print_level": 5}
    cfg = ocp.load_config(HAGER, ["transcription.intervals=8", "solver.codegen=off"])
    comp = compile_config(cfg)
    nlp = comp.nlp
    scaling = make_scaling(nlp, cfg.scaling)
    solver, record = make_solver(nlp, cfg, ipopt_options(cfg, True, log=log), scaling)
    solver(**scaling.solver_inputs(nlp.w0, nlp.lbx, nlp.ubx, nlp.lbg, nlp.ubg))
    assert record["ipopt_options"]["output_file"] == str(log)
    assert "EXIT: Optimal Solution Found" in log.read_text()


def test_schema_lists_the_allowed_options_with_types():
    """The config JSON Schema's solver.ipopt has exactly the allowed names
    (additionalProperties false) with their types and ranges: output_file, max_iter 2**31,
    a negative tol and a wrong choice fail; the shipped fuller options and yes/true pass."""
    from ocp.frontend.schema import config_schema
    schema = config_schema()
    ipopt = schema["properties"]["solver"]["properties"]["ipopt"]
    assert set(ipopt["properties"]) == set(options.ALLOWED)
    assert ipopt["additionalProperties"] is False

    def doc(**kw):
        return {"problem": "p.yaml", "solver": {"ipopt": kw}}
    for bad in ({"output_file": "/tmp/x"}, {"max_iter": 2**31}, {"tol": -1},
                {"linear_solver": "ma27"}, {"max_iter": 2.5}):
        with pytest.raises(jsonschema.ValidationError):
            jsonschema.validate(doc(**bad), schema)
    jsonschema.validate(doc(obj_scaling_factor=1e5, tol=1e-12, recalc_y=True,
                            honor_original_bounds="yes"), schema)
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate({"problem": "p.yaml", "solver": {"max_wall_time": 0}}, schema)


def test_docs_list_every_allowed_and_refused_option():
    """docs/language.md names every allowed option (the table generated by
    options.doc_table()) and every refused one, so the reference cannot drift."""
    text = (ROOT / "docs" / "language.md").read_text()
    assert options.doc_table() in text
    missing = [n for n in options.REFUSED if f"`{n}`" not in text]
    assert not missing, missing
