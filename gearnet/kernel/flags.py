"""The compiler flags of the force kernels: fused multiply-adds and reassociation allowed, never the
no-NaN/no-inf assumptions (a diverging run must still be seen as one). The right-hand side and the
post-pass that evaluates the same bearing laws at the output samples share them, so that a channel
is computed as the integrator computed the force."""
from __future__ import annotations

FASTMATH = {"contract", "arcp", "nsz", "reassoc"}
