"""The core's trajectories do not depend on which numpy or OpenBLAS code path this machine picks.

numpy dispatches its loops by CPU (AVX-512, AVX2 or the baseline) and OpenBLAS picks its kernels by CPU model
(``OPENBLAS_CORETYPE``); both change the last bits of linear algebra (``np.linalg.solve``, ``eigvals``) from
one machine to another. The core integrates in C++ with ``-ffp-contract=off`` and no CPU-dispatched libm
function on its default path (the friction law is a cubic, the contact linear, ``sqrt`` is correctly rounded),
so its trajectories must be bit for bit the same whatever numpy and OpenBLAS do. This runs the bitwise
regression's scenes in a child with every dispatched numpy feature switched off and OpenBLAS on its oldest
x86-64 kernels, and compares the hashes (docs/reliability.rst, "The same numbers on any machine").
"""

from __future__ import annotations

import json
import os
import platform
import subprocess
import sys
from pathlib import Path

try:
    from numpy._core._multiarray_umath import __cpu_dispatch__, __cpu_features__
except ImportError:  # numpy < 2
    from numpy.core._multiarray_umath import __cpu_dispatch__, __cpu_features__  # type: ignore[no-redef]

from test_bitwise import EXPECTED

#: A scene of each kind of integrator: implicit (BDF), explicit pairs with re-integrated events, a fixed step.
_KEYS = ("bdf/impact", "dopri5/impact", "dopri5/no_impact", "sign/impact")

_CHILD = """
import json, sys
sys.path.insert(0, sys.argv[1])
try:
    from numpy._core._multiarray_umath import __cpu_features__
except ImportError:
    from numpy.core._multiarray_umath import __cpu_features__
from test_bitwise import run_hash
keys = sys.argv[2:]
print(json.dumps({"on": sorted(f for f, on in __cpu_features__.items() if on),
                  "hashes": {k: run_hash(k.split("/")[0], no_impact=k.endswith("no_impact")) for k in keys}}))
"""


def test_core_trajectories_are_bitwise_the_same_on_other_numpy_and_openblas_code_paths():
    # Invariant: the same hashes as the bitwise regression, with numpy's dispatched loops and OpenBLAS's
    # CPU-specific kernels replaced by the baseline ones.
    off = [f for f in __cpu_dispatch__ if __cpu_features__.get(f)]
    env = {**os.environ, "NPY_DISABLE_CPU_FEATURES": " ".join(off)}
    if platform.machine() in ("x86_64", "AMD64"):
        env["OPENBLAS_CORETYPE"] = "Prescott"
    r = subprocess.run([sys.executable, "-c", _CHILD, str(Path(__file__).parent), *_KEYS], env=env,
                       capture_output=True, text=True, timeout=600, check=True)
    got = json.loads(r.stdout.strip().splitlines()[-1])
    assert not set(off) & set(got["on"]), "the child still ran numpy's dispatched loops"
    assert got["hashes"] == {k: EXPECTED[k] for k in _KEYS}
