"""gearnet: vibration dynamics of geared drivetrains, composed in YAML from reusable parts."""
from .errors import SpecError, SpecErrors
from .model import Model, load
from .output.results import Results
from .reader import open_results
from .version import __version__  # noqa: F401 - gearnet.__version__

# gearnet.open(path, channels=None): an output (.zarr, .npz) back as Results. Not in __all__, so that
# `from gearnet import *` never shadows the builtin open.
open = open_results  # noqa: A001

__all__ = ["Model", "Results", "SpecError", "SpecErrors", "load", "open_results"]


def open_sweep(path):
    """The table of a sweep (`gearnet sweep`'s .parquet) as a pandas DataFrame (gearnet.sweep.table)."""
    from .sweep.table import open_sweep as _open_sweep
    return _open_sweep(path)


__all__ += ["open_sweep"]
