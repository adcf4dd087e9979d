"""The Rerun recording (.rrd) sink; see gearnet.sinks.rrd.recording."""
from .recording import RrdSink, write_recording
from .style import unit_factor

__all__ = ["RrdSink", "unit_factor", "write_recording"]
