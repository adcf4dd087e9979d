"""The version of gearnet (re-exported as gearnet.__version__), importable from any layer."""
__version__ = "0.1.0"
