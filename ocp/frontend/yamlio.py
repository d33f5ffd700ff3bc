"""Safe YAML loading that remembers where every value came from (file, line, column, key path).

Only plain data is built (mappings, sequences, scalars via the safe constructor); duplicate
keys, merge keys and alias bombs are refused with an :class:`OcpError` naming the line.
"""
from __future__ import annotations

import os
import re
import stat
import unicodedata
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterator

import yaml

from ..errors import OcpError, Where, did_you_mean

MAX_NODES = 200_000
MAX_DEPTH = 200
MAX_FILE_BYTES = 5 * 2**20   # YAML files larger than 5 MiB are refused, unread


def nfkc(name):
    """A name as Python's parser sees an identifier: Unicode NFKC-normalised ('ﬁ' -> 'fi',
    fullwidth 'ｘ' -> 'x'). Non-strings are returned unchanged."""
    return unicodedata.normalize("NFKC", name) if isinstance(name, str) else name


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
    """Parse one YAML value (for --set) with the same rules as the files (an OcpError for a
    value a file may not hold either)."""
    node = yaml.compose(text, Loader=Loader)
    if node is None:
        return None
    return _build(node, "--set", (), {}, [0], 0, {})


@dataclass(frozen=True)
class Tree:
    """Parsed YAML data plus a map from key path (tuple) to 1-based (line, column).

    ``origin`` is empty for a file as read; a tree assembled from parts of one (a phase merged
    over the top-level defaults, :mod:`ocp.frontend.merge`) maps its paths to (the path in the
    file, a note such as " (in phase stance)"), so messages name where a value was written."""
    file: str
    data: Any
    marks: dict = field(repr=False)
    renamed: dict = field(default_factory=dict, repr=False)  # dotted key -> key as written
    origin: dict = field(default_factory=dict, repr=False)   # path -> (source path, note)


def _build(node, file: str, path: tuple, marks: dict, budget: list, depth: int,
           renamed: dict):
    budget[0] += 1
    if budget[0] > MAX_NODES or depth > MAX_DEPTH:
        raise OcpError("document too large or too deeply nested (alias expansion?)", file=file,
                       line=node.start_mark.line + 1, key=_dotted(path) or None)
    marks[path] = (node.start_mark.line + 1, node.start_mark.column + 1)
    if isinstance(node, (yaml.MappingNode, yaml.SequenceNode)) and node.tag not in (
            "tag:yaml.org,2002:map", "tag:yaml.org,2002:seq"):
        kind = node.tag.rsplit(":", 1)[-1] if node.tag.startswith("tag:yaml.org") else node.tag
        raise OcpError(f"mappings and lists are plain, not {kind[:40]}", file=file,
                       line=node.start_mark.line + 1, column=node.start_mark.column + 1,
                       key=_dotted(path) or None)
    if isinstance(node, yaml.MappingNode):
        out: dict = {}
        written: dict = {}   # normalised key -> key as written
        for knode, vnode in node.value:
            if not isinstance(knode, yaml.ScalarNode):
                raise OcpError("mapping keys must be plain words", file=file,
                               line=knode.start_mark.line + 1, key=_dotted(path) or None)
            raw = knode.value
            if knode.tag == "tag:yaml.org,2002:merge" or raw == "<<":
                raise OcpError("YAML merge keys ('<<') are not supported", file=file,
                               line=knode.start_mark.line + 1, key=_dotted(path) or None)
            key = nfkc(raw)
            if key in out:
                first = marks[path + (key,)][0]
                message = (f"duplicate key '{key}' (first on line {first})"
                           if written[key] == raw else same_name(written[key], first, raw,
                                                                  knode.start_mark.line + 1))
                raise OcpError(message, file=file, line=knode.start_mark.line + 1,
                               column=knode.start_mark.column + 1, key=_dotted(path + (key,)))
            written[key] = raw
            if key != raw:
                renamed[_dotted(path + (key,))] = raw
            out[key] = _build(vnode, file, path + (key,), marks, budget, depth + 1, renamed)
            marks[path + (key,)] = (knode.start_mark.line + 1, knode.start_mark.column + 1)
        return out
    if isinstance(node, yaml.SequenceNode):
        return [_build(v, file, path + (i,), marks, budget, depth + 1, renamed)
                for i, v in enumerate(node.value)]
    return _scalar(node, file, path)


# the scalar types a problem or config holds; any other tag (!!python/object, !!binary,
# !!timestamp, ...) is refused rather than constructed
SCALAR_TAGS = frozenset("tag:yaml.org,2002:" + t for t in ("str", "int", "float", "bool", "null"))


def _scalar(node, file: str, path: tuple):
    """A scalar node as a Python value: strings, numbers, booleans, null; an unknown tag, a
    date, an integer too long to convert is a located input error."""
    where = dict(file=file, line=node.start_mark.line + 1, column=node.start_mark.column + 1,
                 key=_dotted(path) or None)
    if node.tag not in SCALAR_TAGS:
        kind = node.tag.rsplit(":", 1)[-1] if node.tag.startswith("tag:yaml.org") else node.tag
        raise OcpError(f"values are strings, numbers, true/false or null, not {kind[:40]}",
                       hint="quote it to make it a string", **where)
    try:
        return yaml.constructor.SafeConstructor().construct_object(node)
    except (ValueError, yaml.YAMLError) as exc:   # 5000-digit integers, ...
        raise OcpError(f"cannot read this value ({str(exc)[:60]})", **where) from None


def same_name(a: str, line_a, b: str, line_b) -> str:
    """The message for two spellings of one name: "'ﬁ' (line 5) and 'fi' (line 7) are the
    same name after Unicode NFKC normalisation"."""
    at = lambda line: f" (line {line})" if line is not None else ""  # noqa: E731
    return (f"'{a}'{at(line_a)} and '{b}'{at(line_b)} are the same name after Unicode NFKC "
            "normalisation")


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
    renamed: dict = {}
    data = {} if root is None else _build(root, file, (), marks, [0], 0, renamed)
    return Tree(file, data, marks, renamed)


def read_text(path: str | Path, limit: int = MAX_FILE_BYTES) -> str:
    """The UTF-8 text of a regular file of at most ``limit`` bytes. Directories, devices
    (/dev/zero) and FIFOs are refused without opening them, larger files after reading at most
    limit + 1 bytes; every failure is an :class:`OcpError` naming the file."""
    name = str(path)
    too_big = (f"file is larger than {limit / 2**20:g} MiB; YAML input is capped at "
               f"{limit} bytes (ocp.frontend.yamlio.MAX_FILE_BYTES)")
    try:
        mode = os.stat(path).st_mode
        if not stat.S_ISREG(mode):
            kind = ("a directory" if stat.S_ISDIR(mode) else "a FIFO" if stat.S_ISFIFO(mode)
                    else "a device" if stat.S_ISCHR(mode) or stat.S_ISBLK(mode) else
                    "a socket" if stat.S_ISSOCK(mode) else "not a regular file")
            raise OcpError(f"cannot read file: it is {kind}, not a regular file", file=name)
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
        with os.fdopen(fd, "rb") as fh:
            st = os.fstat(fh.fileno())   # the file opened may not be the one looked at
            if not stat.S_ISREG(st.st_mode):
                raise OcpError("cannot read file: not a regular file", file=name)
            if st.st_size > limit:
                raise OcpError(too_big, file=name)
            data = fh.read(limit + 1)
    except OSError as exc:
        raise OcpError(f"cannot read file: {exc.strerror}", file=name) from None
    if len(data) > limit:   # grew after the fstat
        raise OcpError(too_big, file=name)
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        raise OcpError("file is not UTF-8 text", file=name) from None


def load_file(path: str | Path) -> Tree:
    """Read (:func:`read_text`: regular files up to MAX_FILE_BYTES) and parse a YAML file;
    a missing, special or oversized file is an :class:`OcpError`."""
    return load_text(read_text(path), str(path))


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
        """The dotted key path as written in the file (``phases.stance.dynamics.x``), with the
        note of an assembled tree (``dynamics.x (in phase stance)`` for an inherited value)."""
        origin = self.tree.origin
        if origin:
            p = self.path
            while p not in origin and p:
                p = p[:-1]
            if p in origin:
                source, note = origin[p]
                return _dotted(source + self.path[len(p):]) + note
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
    def number(self, *, finite: bool = True, minimum: float | None = None,
               maximum: float | None = None, above: float | None = None,
               below: float | None = None, positive: bool = False) -> float:
        """The value as a float: finite unless ``finite=False`` (a NaN never is), within the
        inclusive ``minimum``/``maximum`` and the exclusive ``above``/``below`` (``positive``
        is ``above=0``)."""
        v = self.value
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise self.error(f"expected a number, got {_kind(v)}")
        try:
            x = float(v)
        except OverflowError:   # an integer of thousands of digits
            x = float("inf") if v > 0 else float("-inf")
        if x != x or (finite and x in (float("inf"), float("-inf"))):
            raise self.error(f"expected a finite number, got {_short_number(v)}")
        above = 0.0 if positive and above is None else above
        for bad, say in ((minimum is not None and x < minimum, f"at least {minimum}"),
                         (maximum is not None and x > maximum, f"at most {maximum}"),
                         (above is not None and not x > above,
                          "positive" if above == 0 else f"greater than {above}"),
                         (below is not None and not x < below, f"less than {below}")):
            if bad:
                raise self.error(f"must be {say}, got {_short_number(v)}")
        return x

    def text(self, choices=None) -> str:
        v = self.value
        if not isinstance(v, str):
            raise self.error(f"expected a string, got {_kind(v)}")
        if choices is not None and v not in choices:
            raise self.error(f"'{v}' is not one of {', '.join(choices)}", did_you_mean(v, choices))
        return v

    def integer(self, minimum: int | None = None, maximum: int | None = None) -> int:
        v = self.value
        if isinstance(v, bool) or not isinstance(v, int):
            raise self.error(f"expected an integer, got {_kind(v)}")
        if minimum is not None and v < minimum:
            raise self.error(f"must be at least {minimum}, got {_short_number(v)}")
        if maximum is not None and v > maximum:
            raise self.error(f"must be at most {maximum}, got {_short_number(v)}")
        return v

    def boolean(self) -> bool:
        v = self.value
        if not isinstance(v, bool):
            raise self.error(f"expected true or false, got {_kind(v)}")
        return v


def _short_number(v) -> str:
    """A number as text, a very long integer elided ('1234...5678 (4000 digits)')."""
    text = str(v) if not isinstance(v, int) or abs(v) < 10**30 else None
    if text is None:
        digits = str(abs(v))
        text = f"{'-' if v < 0 else ''}{digits[:6]}...{digits[-4:]} ({len(digits)} digits)"
    return text


def _kind(v) -> str:
    if v is None:
        return "nothing (null)"
    if isinstance(v, bool):
        return f"a boolean ({v})"
    if isinstance(v, (int, float)):
        return f"a number ({_short_number(v)})"
    if isinstance(v, str):
        return f"a string ('{v[:40]}')"
    if isinstance(v, list):
        return "a list"
    if isinstance(v, dict):
        return "a mapping"
    return type(v).__name__
