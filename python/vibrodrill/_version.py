"""The one version of vibrodrill: pyproject.toml (scikit-build-core's regex provider) and CMakeLists.txt read it."""

__version__ = "0.3.0"
