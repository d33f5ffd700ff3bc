"""The project's one error type: a ValueError that says where (file, line, key path), what and how to fix."""
from __future__ import annotations

from dataclasses import dataclass


class OcpError(ValueError):
    """A user-facing error. ``str(err)`` is one line: ``file:line:col: key.path: message``."""

    def __init__(self, message: str, *, file: str | None = None, line: int | None = None,
                 column: int | None = None, key: str | None = None, hint: str | None = None):
        self.message, self.file, self.line, self.column, self.key, self.hint = (
            message, file, line, column, key, hint)
        super().__init__(self.format())

    def format(self) -> str:
        where = ""
        if self.file:
            where = self.file
            if self.line is not None:
                where += f":{self.line}"
                if self.column is not None:
                    where += f":{self.column}"
            where += ": "
        key = f"{self.key}: " if self.key else ""
        hint = f" ({self.hint})" if self.hint else ""
        return printable(f"{where}{key}{self.message}{hint}")


_UNPRINTABLE = {c: f"\\x{c:02x}" for c in (*range(0x20), 0x7f)} | {
    c: f"\\u{c:04x}" for c in (*range(0x80, 0xa0), 0x200e, 0x200f, *range(0x202a, 0x202f),
                                *range(0x2066, 0x206a))}


def printable(text: str) -> str:
    """``text`` with control characters and bidirectional overrides escaped (\\x1b,
    \\u202e): user text echoed in a message cannot move the cursor, recolour the terminal or
    reorder what is shown."""
    return text.translate(_UNPRINTABLE)


class SolveFailed(RuntimeError):
    """Raised only with ``strict=True`` when Ipopt did not reach an optimal point."""


def did_you_mean(word: str, options) -> str | None:
    """A 'did you mean ...' hint for a misspelt key or name, or None."""
    import difflib
    close = difflib.get_close_matches(str(word), [str(o) for o in options], n=1, cutoff=0.6)
    return f"did you mean '{close[0]}'?" if close else None


@dataclass(frozen=True)
class Where:
    """A position in a YAML source: file, 1-based line and column, dotted key path."""
    file: str
    line: int | None
    column: int | None
    key: str

    def error(self, message: str, hint: str | None = None) -> OcpError:
        return OcpError(message, file=self.file, line=self.line, column=self.column,
                        key=self.key, hint=hint)


class Interrupted(KeyboardInterrupt):
    """SIGINT or SIGTERM during a step that cannot stop at an iterate (a C compilation, see
    ocp.nlp.codegen): the step was cleaned up (compiler killed, temporary files removed) and
    abandoned. ``signal_name`` is "SIGINT" or "SIGTERM" (the CLI exits 130 or 143)."""

    def __init__(self, signal_name: str):
        super().__init__(signal_name)
        self.signal_name = signal_name
