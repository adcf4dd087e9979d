"""Command line: `gearnet info|modes|campbell|run|report|wind|schema|warmup`, one module per command.

Each command module adds its own subparser (`add_parser(sub, common)`, `common` the parent parser
of the options every command takes) and runs it (`run(args)`); the commands import the model,
numpy and the unit registry inside `run` so that `gearnet --help` does not pay for them.

Global options, before or after the command: --debug (tracebacks), --quiet (warnings and errors
only), --verbose (timings, file paths, the kernel compile, the step check's numbers); --version.
Messages go to stderr (gearnet.cli.console), data (tables, JSON, the report) to stdout. A closed
pipe (`gearnet info X | head -2`) ends quietly with exit 0.

Exit codes: 0 done, 1 a run that diverged or stopped early (its results are still saved),
2 bad input or usage (spec errors, missing file, bad unit or option; one line per problem),
3 an internal error (a bug: one line, the traceback with --debug), 130 interrupted.
"""
from __future__ import annotations

import argparse
import os
import sys

from . import (
    campbell,
    info,
    life,  # gearnet life (gearnet.design)
    modes,
    report,
    run,
    schema,
    sweep,  # gearnet sweep (gearnet.sweep)
    warmup,
    wind,
)
from .common import UsageError
from .console import NORMAL, QUIET, VERBOSE, Console

COMMANDS = (info, modes, campbell, run, report, wind, schema)
EXIT_OK, EXIT_DIVERGED, EXIT_INPUT, EXIT_INTERNAL, EXIT_INTERRUPTED = 0, 1, 2, 3, 130
MAX_MESSAGE = 400  # characters of an internal error's message on its one line
COMMANDS += (sweep, life, warmup)

__all__ = ["UsageError", "build_parser", "main"]


def _global_options(parser, default):
    """--debug, --quiet, --verbose: on the main parser (default False) and on every command
    (default SUPPRESS, so that a value given before the command is kept)."""
    parser.add_argument("--debug", action="store_true", default=default, help="show the full traceback on errors")
    level = parser.add_mutually_exclusive_group()
    level.add_argument("-q", "--quiet", action="store_true", default=default,
                       help="print warnings and errors only (no progress)")
    level.add_argument("-v", "--verbose", action="store_true", default=default,
                       help="more detail: timings, file paths, the kernel compile, the step check's numbers")


def build_parser() -> argparse.ArgumentParser:
    from ..version import __version__
    p = argparse.ArgumentParser(prog="gearnet", description="Vibration dynamics of geared drivetrains.")
    p.add_argument("--version", action="version", version=f"gearnet {__version__}")
    _global_options(p, False)
    common = argparse.ArgumentParser(add_help=False)
    _global_options(common, argparse.SUPPRESS)
    sub = p.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    for command in COMMANDS:
        command.add_parser(sub, common)
    return p


def _silence_stdout() -> None:
    """After a closed pipe: stdout to /dev/null, so that the interpreter's last flush is quiet."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    except (AttributeError, OSError, ValueError):  # no real file behind sys.stdout (tests)
        pass


def _one_line(text, limit=MAX_MESSAGE) -> str:
    text = " ".join(str(text).split())
    return text if len(text) <= limit else text[:limit - 3] + "..."


def main(argv=None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help, --version, or argparse's own usage error (exit 2)
        return exc.code if isinstance(exc.code, int) else (0 if exc.code is None else EXIT_INPUT)
    prog = f"gearnet {args.command}"
    if args.quiet and args.verbose:
        print(f"{prog}: error: --quiet and --verbose exclude each other", file=sys.stderr)
        return EXIT_INPUT
    args.console = Console(QUIET if args.quiet else VERBOSE if args.verbose else NORMAL, prog=prog)

    def failed(message, code):
        if args.debug:
            import traceback
            traceback.print_exc()
        try:
            print(message, file=sys.stderr)
        except (OSError, ValueError):
            pass
        return code

    from ..errors import GearnetError, SpecError, SpecErrors
    from .stages import announce_compiles
    try:
        with announce_compiles(args.console):
            code = args.func(args)
        sys.stdout.flush()  # a closed pipe shows here, not in the interpreter's last flush
        return code
    except BrokenPipeError:
        _silence_stdout()
        return EXIT_OK
    except KeyboardInterrupt:
        return failed(f"{prog}: interrupted", EXIT_INTERRUPTED)
    except (SpecError, SpecErrors) as exc:
        return failed(str(exc), EXIT_INPUT)
    except UsageError as exc:
        return failed(f"{prog}: error: {exc}", EXIT_INPUT)
    except GearnetError as exc:  # an output that cannot be written, a damaged results file: says where
        return failed(f"{prog}: error: {_one_line(exc)}", EXIT_INPUT)
    except (OSError, ValueError) as exc:
        # A file that cannot be read or written, or a model the analyses reject (unstable, ...).
        where = f"{args.file}: " if getattr(args, "file", None) else ""
        return failed(f"{prog}: error: {where}{exc}".replace("\n", " "), EXIT_INPUT)
    except Exception as exc:  # noqa: BLE001 - a bug: one line, not a traceback
        hint = "" if args.debug else " (run with --debug for the traceback)"
        return failed(f"{prog}: internal error: {type(exc).__name__}: {_one_line(exc)}{hint}", EXIT_INTERNAL)
