"""gearnet: vibration dynamics of geared drivetrains, composed in YAML from reusable parts."""
from .errors import SpecError, SpecErrors
from .model import Model, load
from .results import Results

__version__ = "0.1.0"
__all__ = ["Model", "Results", "SpecError", "SpecErrors", "load"]
