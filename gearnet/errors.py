"""Errors raised for problems in input specs."""

from __future__ import annotations

from collections.abc import Iterable


class SpecError(Exception):
    """One problem in an input file, located by file, line and dotted key."""

    def __init__(self, message, file=None, line=None, key=None):
        super().__init__(message)
        self.message = message
        self.file = file
        self.line = line
        self.key = key

    def __str__(self):
        where = ":".join(str(p) for p in (self.file, self.line) if p is not None)
        parts = [p for p in (where, self.key) if p]
        return ": ".join(parts + [str(self.message)])

    def __repr__(self):
        return (f"SpecError({self.message!r}, file={self.file!r}, "
                f"line={self.line!r}, key={self.key!r})")


class SpecWarning(SpecError):
    """Something in an input file that is accepted but worth a look, located like a SpecError;
    printed as `file:line: key: warning: message` (gearnet.assembly.parse.Spec.warnings)."""

    def __str__(self):
        where = ":".join(str(p) for p in (self.file, self.line) if p is not None)
        parts = [p for p in (where, self.key) if p]
        return ": ".join(parts + ["warning", str(self.message)])


class SpecErrors(Exception):
    """Several SpecErrors reported together, one per line."""

    def __init__(self, errors: Iterable[SpecError]):
        self.errors = list(errors)
        super().__init__(self.errors)

    def __str__(self):
        return "\n".join(str(e) for e in self.errors)


class GearnetError(Exception):
    """A problem with the user's files or arguments, not a bug: the command line reports it on one
    line with exit code 2 (gearnet.cli)."""


class OutputError(GearnetError, OSError):
    """An output that cannot be written (its folder, its disk), naming the path: the older file at
    the path is left as it was."""


class ResultsFileError(GearnetError, ValueError):
    """A results file (.npz, .zarr) that gearnet.open cannot read: damaged, or not gearnet's."""


class PatternError(GearnetError, ValueError):
    """A channel pattern that is not a pattern (not a string, empty)."""


class UnknownChannel(GearnetError, KeyError):
    """A channel pattern that matches no channel of the run (a KeyError, as a missing key)."""

    def __str__(self):  # the message, not KeyError's repr of it
        return str(self.args[0]) if self.args else ""


QUOTE_MAX = 80  # characters of user text an error message quotes


def quoted(value, limit: int = QUOTE_MAX) -> str:
    """repr(value), cut to `limit` characters with "..." (a long pattern or value in a message)."""
    r = repr(value)
    return r if len(r) <= limit else r[:limit - 4] + "..." + r[-1]
