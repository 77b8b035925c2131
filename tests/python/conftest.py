import sys
from pathlib import Path

# tests/reference holds the independent scipy model shared with the benchmarks.
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
