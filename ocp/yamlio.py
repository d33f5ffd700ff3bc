"""Safe YAML loading that remembers where every value came from (file, line, column, key path).

Only plain data is built (mappings, sequences, scalars via the safe constructor); duplicate
keys, merge keys and alias bombs are refused with an :class:`OcpError` naming the line.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterator

import yaml

from .errors import OcpError, Where, did_you_mean

MAX_NODES = 200_000
MAX_DEPTH = 200


class PyLoader(yaml.SafeLoader):
    """SafeLoader that also reads YAML 1.2 floats such as 1e-8 (YAML 1.1 wants 1.0e-8)."""


class Loader(getattr(yaml, "CSafeLoader", PyLoader)):
    """The same with libyaml's parser (about 10x faster) when PyYAML has it."""


for _loader in {PyLoader, Loader}:
    _loader.add_implicit_resolver(
        "tag:yaml.org,2002:float",
        re.compile(r"""^(?:[-+]?(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+]?[0-9]+)?
                        |[-+]?(?:[0-9][0-9_]*)(?:[eE][-+]?[0-9]+)
                        |\.[0-9_]+(?:[eE][-+]?[0-9]+)?
                        |[-+]?\.(?:inf|Inf|INF)
                        |\.(?:nan|NaN|NAN))$""", re.X),
        list("-+0123456789."))


def load_scalar(text: str):
    """Parse one YAML value (for --set) with the same rules as the files."""
    return yaml.load(text, Loader=Loader)


@dataclass(frozen=True)
class Tree:
    """Parsed YAML data plus a map from key path (tuple) to 1-based (line, column)."""
    file: str
    data: Any
    marks: dict = field(repr=False)


def _build(node, file: str, path: tuple, marks: dict, budget: list, depth: int):
    budget[0] += 1
    if budget[0] > MAX_NODES or depth > MAX_DEPTH:
        raise OcpError("document too large or too deeply nested (alias expansion?)", file=file,
                       line=node.start_mark.line + 1, key=_dotted(path) or None)
    marks[path] = (node.start_mark.line + 1, node.start_mark.column + 1)
    if isinstance(node, yaml.MappingNode):
        out: dict = {}
        for knode, vnode in node.value:
            if not isinstance(knode, yaml.ScalarNode):
                raise OcpError("mapping keys must be plain words", file=file,
                               line=knode.start_mark.line + 1, key=_dotted(path) or None)
            key = knode.value
            if knode.tag == "tag:yaml.org,2002:merge" or key == "<<":
                raise OcpError("YAML merge keys ('<<') are not supported", file=file,
                               line=knode.start_mark.line + 1, key=_dotted(path) or None)
            if key in out:
                raise OcpError(f"duplicate key '{key}' (first on line {marks[path + (key,)][0]})",
                               file=file, line=knode.start_mark.line + 1,
                               column=knode.start_mark.column + 1, key=_dotted(path + (key,)))
            out[key] = _build(vnode, file, path + (key,), marks, budget, depth + 1)
            marks[path + (key,)] = (knode.start_mark.line + 1, knode.start_mark.column + 1)
        return out
    if isinstance(node, yaml.SequenceNode):
        return [_build(v, file, path + (i,), marks, budget, depth + 1)
                for i, v in enumerate(node.value)]
    return yaml.constructor.SafeConstructor().construct_object(node)


def _dotted(path: tuple) -> str:
    out = ""
    for p in path:
        out += f"[{p}]" if isinstance(p, int) else (f".{p}" if out else str(p))
    return out


def load_text(text: str, file: str = "<string>") -> Tree:
    """Parse YAML text into a :class:`Tree`; syntax errors become :class:`OcpError`."""
    try:
        try:
            root = yaml.compose(text, Loader=Loader)
        except yaml.YAMLError:   # the pure-Python parser's messages name the character
            root = yaml.compose(text, Loader=PyLoader)
    except RecursionError:       # PyYAML's composer recurses once per nesting level
        raise OcpError(f"document nested too deeply (more than {MAX_DEPTH} levels are "
                       "refused)", file=file) from None
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        raise OcpError(f"malformed YAML: {exc.problem or exc.context}", file=file,
                       line=mark.line + 1 if mark else None,
                       column=mark.column + 1 if mark else None) from None
    except yaml.YAMLError as exc:
        raise OcpError(f"malformed YAML: {exc}", file=file) from None
    marks: dict = {}
    data = {} if root is None else _build(root, file, (), marks, [0], 0)
    return Tree(file, data, marks)


def load_file(path: str | Path) -> Tree:
    """Read and parse a YAML file; a missing file is an :class:`OcpError`."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise OcpError(f"cannot read file: {exc.strerror}", file=str(path)) from None
    except UnicodeDecodeError:
        raise OcpError("file is not UTF-8 text", file=str(path)) from None
    return load_text(text, str(path))


@dataclass(frozen=True)
class View:
    """A located value inside a :class:`Tree`: ``view.value`` plus ``view.where()`` for errors."""
    tree: Tree
    path: tuple = ()

    @property
    def value(self) -> Any:
        v = self.tree.data
        for p in self.path:
            v = v[p]
        return v

    @property
    def key(self) -> str:
        return _dotted(self.path)

    def where(self) -> Where:
        p = self.path
        while p not in self.tree.marks and p:
            p = p[:-1]
        line, col = self.tree.marks.get(p, (None, None))
        return Where(self.tree.file, line, col, self.key or "(top level)")

    def error(self, message: str, hint: str | None = None) -> OcpError:
        return self.where().error(message, hint)

    # mapping access -----------------------------------------------------------------------
    def mapping(self, allowed=None, required=()) -> "View":
        """Check this value is a mapping with only ``allowed`` keys and all ``required`` ones."""
        v = self.value
        if v is None:
            v = {}
        if not isinstance(v, dict):
            raise self.error(f"expected a mapping, got {_kind(v)}")
        if allowed is not None:
            for k in v:
                if k not in allowed:
                    raise self[k].error(f"unknown key '{k}'", did_you_mean(k, allowed)
                                        or "allowed: " + ", ".join(sorted(allowed)))
        for k in required:
            if k not in v:
                raise self.error(f"missing required key '{k}'")
        return self

    def has(self, key) -> bool:
        v = self.value
        return isinstance(v, dict) and key in v

    def __getitem__(self, key) -> "View":
        return View(self.tree, self.path + (key,))

    def get(self, key, default=None):
        v = self.value
        return v.get(key, default) if isinstance(v, dict) else default

    def items(self) -> Iterator[tuple[str, "View"]]:
        v = self.value
        if v is None:
            return iter(())
        if not isinstance(v, dict):
            raise self.error(f"expected a mapping, got {_kind(v)}")
        return ((k, self[k]) for k in v)

    def seq(self) -> list["View"]:
        v = self.value
        if not isinstance(v, list):
            raise self.error(f"expected a list, got {_kind(v)}")
        return [self[i] for i in range(len(v))]

    # scalars ------------------------------------------------------------------------------
    def number(self) -> float:
        v = self.value
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise self.error(f"expected a number, got {_kind(v)}")
        return float(v)

    def text(self, choices=None) -> str:
        v = self.value
        if not isinstance(v, str):
            raise self.error(f"expected a string, got {_kind(v)}")
        if choices is not None and v not in choices:
            raise self.error(f"'{v}' is not one of {', '.join(choices)}", did_you_mean(v, choices))
        return v

    def integer(self, minimum: int | None = None) -> int:
        v = self.value
        if isinstance(v, bool) or not isinstance(v, int):
            raise self.error(f"expected an integer, got {_kind(v)}")
        if minimum is not None and v < minimum:
            raise self.error(f"must be at least {minimum}, got {v}")
        return v

    def boolean(self) -> bool:
        v = self.value
        if not isinstance(v, bool):
            raise self.error(f"expected true or false, got {_kind(v)}")
        return v


def _kind(v) -> str:
    if v is None:
        return "nothing (null)"
    if isinstance(v, bool):
        return f"a boolean ({v})"
    if isinstance(v, (int, float)):
        return f"a number ({v})"
    if isinstance(v, str):
        return f"a string ('{v[:40]}')"
    if isinstance(v, list):
        return "a list"
    if isinstance(v, dict):
        return "a mapping"
    return type(v).__name__
