"""``python -m ridelib.symbolic [NAME ...]``: regenerate ridelib/_generated/."""

import sys

from .codegen import write_all

for path in write_all(sys.argv[1:] or None):
    print(f"wrote {path}")
