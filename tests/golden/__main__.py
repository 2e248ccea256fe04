"""``python -m tests.golden <results folder of a smoke build>``: refresh the committed copy of the
CPU family that made that build."""
import sys
from pathlib import Path

from . import write

print(f"wrote {write(Path(sys.argv[1]))}")
