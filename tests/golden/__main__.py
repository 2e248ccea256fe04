"""``python -m tests.golden <results folder of a smoke build>``: refresh the committed copy."""
import sys
from pathlib import Path

from . import write

write(Path(sys.argv[1]))
