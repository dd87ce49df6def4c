import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
# the derivations package lives at the project root (it is a development tool, not installed)
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))
