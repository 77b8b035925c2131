import signal
import sys
import threading
from pathlib import Path

# tests/reference holds the independent scipy model shared with the benchmarks.
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import pytest


@pytest.fixture
def sigint_raises():
    """SIGINT raises KeyboardInterrupt in this test, even where the runner ignores it (some CI runners do)."""
    if threading.current_thread() is not threading.main_thread():
        pytest.skip("signal handlers can only be installed from the main thread")
    try:
        previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    except (ValueError, OSError) as e:  # pragma: no cover - an embedded interpreter without signals
        pytest.skip(f"cannot install a SIGINT handler here: {e}")
    yield
    signal.signal(signal.SIGINT, previous)
