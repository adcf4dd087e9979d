"""The Rerun recording (.rrd) sink; see gearnet.sinks.rrd.recording."""
import os

# Rerun's file writer logs its own failures (a full disk) on stderr, several lines, then fails the
# flush with "File-writer thread shut down prematurely": the sink reports the OS's cause on one
# line instead (recording.RrdSink). Only where the user set no RUST_LOG of their own; read by
# rerun when it is first imported.
os.environ.setdefault("RUST_LOG", "warn,re_log_encoding::rrd=off,re_sdk::recording_stream=off")

from .recording import RrdSink, write_recording  # noqa: E402
from .style import unit_factor  # noqa: E402

__all__ = ["RrdSink", "unit_factor", "write_recording"]
