"""Sphinx configuration of the vibrodrill documentation.

Build (warnings are errors, as in scripts/test.sh)::

    .venv/bin/python -m sphinx -W --keep-going -b html docs docs/_build/html

The API reference is generated from the docstrings of the *installed* package (editable in a dev tree,
a plain ``pip install ".[test]"`` in CI), so the compiled ``vibrodrill._core`` is importable; nothing here
puts the source tree on ``sys.path``. Its module list lives in one place, ``api.rst``.
"""

from __future__ import annotations

import importlib.util
import inspect
import pkgutil
import re
from pathlib import Path
from typing import Any

from sphinx.util import logging

import vibrodrill

project = "vibrodrill"
author = "the vibrodrill authors"
copyright = "the vibrodrill authors, BSD-3-Clause"  # noqa: A001 (Sphinx's own name)
release = vibrodrill.__version__
version = release

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.viewcode",
    "numpydoc",
    "myst_parser",
    "sphinx_gallery.gen_gallery",
]
# No intersphinx: the build machines have no network to fetch other projects' inventories.

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
# README.md is the folder's page list for people browsing the repository, not a page of the site. The two
# tables under performance/ are generated fragments that performance.md already reproduces in its sections 4 and 6.
exclude_patterns = ["_build", "README.md", "performance/*.md", "gallery/*.ipynb", "gallery/*.py", "gallery/*.zip",
                    "gallery/*.json", "gallery/*.codeobj.json"]

# --- Markdown pages (performance.md, paper/REPRODUCTION.md) ---
myst_heading_anchors = 3

# --- The gallery: examples/plot_*.py, run at every build (each a few seconds at a reduced resolution) ---
sphinx_gallery_conf = {
    "examples_dirs": "../examples",
    "gallery_dirs": "gallery",
    "filename_pattern": r"/plot_",
    "within_subsection_order": "FileNameSortKey",  # plot_01_ ... plot_08_: from one run to the atlas
    "download_all_examples": False,
    "show_memory": False,
    "abort_on_example_error": True,
    "image_scrapers": ("matplotlib",),
}

# --- API reference ---
autodoc_member_order = "bysource"
autodoc_typehints = "none"  # numpydoc docstrings already state every parameter's type, with its unit
autodoc_default_options = {"show-inheritance": True}
numpydoc_show_class_members = False  # autodoc's :members: lists them; numpydoc would list them a second time
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False


# The API reference: api.rst's toctree lists one page per module, ``api/<module>``, and _write_api_pages
# writes those pages (git-ignored) before Sphinx reads them. autosummary's own page generation is not used: it
# looks a name up attribute by attribute, so it takes the module ``vibrodrill.simulate`` for the function
# ``vibrodrill.simulate`` that the package exports under the same name.
autosummary_generate = False
API_LIST = Path(__file__).parent / "api.rst"


def _kind(obj: Any) -> str:
    if inspect.ismodule(obj):
        return "module"
    if inspect.isclass(obj) and issubclass(obj, BaseException):
        return "exception"
    if inspect.isclass(obj):
        return "class"
    if callable(obj):
        return "function"
    return "data"


# The package's public names (its __all__). Each is documented once, on the package's page, under the name it
# is imported by (``vibrodrill.X``); the page of the module that defines it links there instead of repeating it.
# A name that is also a submodule's name (the function ``simulate`` of the module ``vibrodrill.simulate``) cannot
# have a description of its own under that name: it is documented on its module's page, and the package's page
# links there.
_PUBLIC = {n: _kind(getattr(vibrodrill, n)) for n in vibrodrill.__all__ if not n.startswith("__")}
_SHADOWED = {
    n for n, kind in _PUBLIC.items() if kind != "module" and importlib.util.find_spec(f"vibrodrill.{n}") is not None
}
_SECTIONS = {
    "function": "Entry points",
    "class": "Parameter and result types",
    "exception": "Errors",
    "data": "Constants",
    "module": "Subpackages",
}


def _target(name: str) -> str:
    """Where the public name ``name`` is documented."""
    obj = getattr(vibrodrill, name)
    if name in _SHADOWED:
        return f"{obj.__module__}.{obj.__qualname__}"
    return obj.__name__ if inspect.ismodule(obj) else f"vibrodrill.{name}"


def _entry(name: str, kind: str) -> list[str]:
    """The description of one public name on the package's page."""
    if kind == "module":
        return [f"* :mod:`{_target(name)}`"]
    if name in _SHADOWED:
        see = f":py:obj:`{_target(name)}`"
        return [f"``vibrodrill.{name}`` shares its name with the module :mod:`vibrodrill.{name}`: see {see}.", ""]
    return [f".. auto{kind}:: vibrodrill.{name}"] + (["   :members:"] if kind == "class" else []) + [""]


def _package_page() -> str:
    lines = ["vibrodrill", "==========", "", ".. automodule:: vibrodrill", ""]
    for kind, title in _SECTIONS.items():
        names = [n for n, k in _PUBLIC.items() if k == kind]
        if not names:
            continue
        lines += [title, "-" * len(title), ""]
        if kind != "module":
            # a table of the section's names, each with its first docstring line, linked to its description
            lines += [".. autosummary::", ""] + [f"   ~{_target(n).removeprefix('vibrodrill.')}" for n in names] + [""]
        for n in names:
            lines += _entry(n, kind)
        lines.append("")
    return "\n".join(lines)


def _module_page(modname: str) -> str:
    lines = [modname, "=" * len(modname), "", f".. automodule:: {modname}", "   :members:", ""]
    public = [
        n
        for n, kind in _PUBLIC.items()
        if n not in _SHADOWED and kind != "module" and getattr(getattr(vibrodrill, n), "__module__", None) == modname
    ]
    if public:
        links = ", ".join(f":py:obj:`vibrodrill.{n}`" for n in public)
        lines += [".. rubric:: Public names defined here", "", f"Documented on the package's page: {links}.", ""]
    return "\n".join(lines)


def _skip_reexported(app: Any, what: str, name: str, obj: Any, skip: bool, options: Any) -> bool | None:
    """Skip, on a module's page, the members that the package's page documents as ``vibrodrill.X``."""
    if what == "module" and name in _PUBLIC and name not in _SHADOWED and getattr(vibrodrill, name) is obj:
        return True
    return None


def _listed_modules() -> list[str]:
    """The modules in api.rst's toctree (its indented block), the one list of the API reference."""
    text = API_LIST.read_text(encoding="utf-8")
    block = re.search(r"^\.\. toctree::\n((?:[ \t]+.*\n|\n)*)", text, flags=re.MULTILINE)
    return re.findall(r"^\s+api/(vibrodrill[\w.]*)\s*$", block.group(1) if block else "", flags=re.MULTILINE)


def _write_api_pages(app: Any) -> None:
    """Write a page per listed module; warn (an error under -W) when the list and the installed package differ."""
    log = logging.getLogger(__name__)
    listed = _listed_modules()
    installed = {"vibrodrill"} | {
        m.name
        for m in pkgutil.walk_packages(vibrodrill.__path__, "vibrodrill.")
        if not any(part.startswith("_") for part in m.name.split("."))
    }
    missing = sorted(installed - set(listed))
    if missing:
        log.warning("api.rst: the module list lacks %s (modules of the installed package)", ", ".join(missing))
    folder = Path(app.srcdir) / "api"
    folder.mkdir(exist_ok=True)
    for page in folder.glob("*.rst"):
        if page.stem not in listed:
            page.unlink()
    for modname in listed:
        if modname not in installed:
            log.warning("api.rst: lists %s, which the installed package does not have", modname)
            continue
        page = folder / f"{modname}.rst"
        text = _package_page() if modname == "vibrodrill" else _module_page(modname)
        if not page.exists() or page.read_text(encoding="utf-8") != text:
            page.write_text(text, encoding="utf-8")  # unchanged pages keep their time: incremental builds stay so


def setup(app: Any) -> None:
    app.connect("autodoc-skip-member", _skip_reexported)
    app.connect("builder-inited", _write_api_pages)


# --- HTML ---
html_theme = "alabaster"
html_title = f"vibrodrill {release}"
html_static_path: list[str] = []
html_theme_options = {
    "description": "percussive-rotary drill simulator",
    "fixed_sidebar": True,
    "page_width": "1240px",  # the code examples are written 110-120 columns wide
    "sidebar_width": "230px",
    "body_max_width": "none",
}
