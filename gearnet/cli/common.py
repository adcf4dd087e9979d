"""What the commands share: the usage error, option values with units, the model loader, number
formatting. Light at import (no numpy, no model)."""
from __future__ import annotations


class UsageError(Exception):
    """A bad command-line value: reported on one line, exit 2."""


def si(value, quantity, option):
    """A command-line number with an optional unit, in SI; UsageError naming the option."""
    from ..input.units import UnitError, to_si
    try:
        return to_si(value, quantity)
    except UnitError as exc:
        raise UsageError(f"{option}: {exc}") from None


def positive(value, quantity, option):
    v = si(value, quantity, option)
    if not v > 0:
        raise UsageError(f"{option}: must be positive, got {value!r}")
    return v


def add_set_option(parser):
    """`--set KEY=VALUE`, repeatable: change any key of the assembly as editing the file would."""
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="change a key of the assembly, e.g. --set loads.rotor_torque.wind.mean='9 m/s' "
                             "(repeatable; VALUE as in YAML, units allowed)")


def load_model(path, overrides=None):
    from .. import model
    return model.load(path, overrides=overrides)


def clean(x, scale):
    """0 for values that are round-off next to `scale` (a fixed member's -4e-14 rad/s)."""
    return 0.0 if abs(x) <= 1e-9 * max(scale, 1e-300) else x


def g(x, digits=6):
    return f"{x:.{digits}g}"
