"""Components: bodies, connectors and loads, one type a file, registered by name (base.py).

Importing this package imports every module in it, and so registers every type defined here;
`registry(role)` lists them.
"""
import importlib
import pkgutil

from ..output.channel_spec import ChannelSpec
from .base import Component, Connector, Group, Load, PostPass, SinkHint, registry, unregister

for _module in pkgutil.iter_modules(__path__):
    importlib.import_module(f"{__name__}.{_module.name}")

__all__ = ["ChannelSpec", "Component", "Connector", "Group", "Load", "PostPass", "SinkHint", "registry", "unregister"]
