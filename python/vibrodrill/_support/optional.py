"""The one helper for optional imports: modules a feature needs that ``import vibrodrill`` must not load."""

from __future__ import annotations

import importlib
from types import ModuleType

#: How to install each optional top-level module.
_INSTALL = {
    "pandas": "pip install 'vibrodrill[pandas]'",
    "xarray": "pip install 'vibrodrill[xarray]'",
    "dask": "pip install 'vibrodrill[dask]'",
    "distributed": "pip install 'vibrodrill[dask]'",
    "matplotlib": "pip install matplotlib",
}


def optional_import(name: str, feature: str) -> ModuleType:
    """Import module ``name`` (``"pandas"``, ``"matplotlib.pyplot"``, ...) for ``feature``.

    Raises
    ------
    ImportError
        Naming the feature, the missing package and the command that installs it.
    """
    try:
        return importlib.import_module(name)
    except ImportError as e:
        top = name.split(".", 1)[0]
        hint = _INSTALL.get(top, f"pip install {top}")
        raise ImportError(f"{feature} needs {top}, which is not installed: {hint}") from e
