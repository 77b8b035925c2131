"""The package's own plumbing, below the physics: strict argument conversion and checks (``checks``), the one
fan-out over threads or executors with progress and Ctrl-C (``parallel``), read-only results (``frozen``), the
strict JSON writer (``jsonio``) and optional imports with their install hint (``optional``).

Imports only ``vibrodrill._core`` (the extension) and the standard library, numpy and tqdm.
"""
