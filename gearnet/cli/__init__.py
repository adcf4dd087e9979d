"""Command line: `gearnet info|modes|run|report|wind|schema`, one module per command.

Each command module adds its own subparser (`add_parser(sub)`) and runs it (`run(args)`);
the commands import the model, numpy and the unit registry inside `run` so that `gearnet --help`
does not pay for them.

Exit codes: 0 ok, 1 a run that diverged or stopped early (its results are still saved),
2 a problem with the input (spec errors, missing file, bad unit or option), 130 interrupted.
"""
from __future__ import annotations

import argparse
import sys

from . import info, modes, report, run, schema, wind
from . import sweep  # gearnet sweep (gearnet.sweep)
from .common import UsageError

COMMANDS = (info, modes, run, report, wind, schema)
COMMANDS += (sweep,)

__all__ = ["UsageError", "build_parser", "main"]


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="gearnet", description="Vibration dynamics of geared drivetrains.")
    p.add_argument("--debug", action="store_true", help="show the full traceback on errors")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    for command in COMMANDS:
        command.add_parser(sub)
    return p


def main(argv=None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help, or argparse's own usage error (exit 2)
        return exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 2)
    from ..errors import SpecError, SpecErrors
    prog = f"gearnet {args.command}"
    try:
        return args.func(args)
    except KeyboardInterrupt:
        print(f"{prog}: interrupted", file=sys.stderr)
        return 130
    except (SpecError, SpecErrors) as exc:
        if args.debug:
            raise
        print(str(exc), file=sys.stderr)
        return 2
    except UsageError as exc:
        if args.debug:
            raise
        print(f"{prog}: error: {exc}", file=sys.stderr)
        return 2
    except (OSError, ValueError) as exc:
        # A file that cannot be read or written, or a model the analyses reject (unstable, ...).
        if args.debug:
            raise
        where = f"{args.file}: " if getattr(args, "file", None) else ""
        print(f"{prog}: error: {where}{exc}".replace("\n", " "), file=sys.stderr)
        return 2
