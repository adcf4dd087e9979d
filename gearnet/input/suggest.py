"""'Did you mean' suggestions for misspelt names and keys."""
from __future__ import annotations

import difflib


def did_you_mean(name, candidates) -> str:
    """' (did you mean 'x'?)' for the closest candidate, or '' when none is close."""
    name = str(name)
    if len(name) > 100:  # no misspelling of a key is that long
        return ""
    near = difflib.get_close_matches(name, [str(c) for c in candidates], n=1)
    return f" (did you mean {near[0]!r}?)" if near else ""
