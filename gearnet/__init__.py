"""gearnet: vibration dynamics of geared drivetrains, composed in YAML from reusable parts."""
from .errors import SpecError, SpecErrors
from .model import Model, load
from .results import Results

__version__ = "0.1.0"
__all__ = ["Model", "Results", "SpecError", "SpecErrors", "load"]


def open_sweep(path):
    """The table of a sweep (`gearnet sweep`'s .parquet) as a pandas DataFrame (gearnet.sweep.table)."""
    from .sweep.table import open_sweep as _open_sweep
    return _open_sweep(path)


__all__ += ["open_sweep"]
