"""The package's floors: each folder imports only from the folders below it, and the heavy optional libraries are
imported only by the layer that owns them.

The order, top to bottom: ``cli`` -> ``paper`` -> ``plotting`` -> ``studies`` -> ``analysis`` -> ``core`` ->
``_support`` -> ``_core`` (the compiled extension). Every import statement counts, at module level or inside a
function, under ``TYPE_CHECKING`` or not: a lazy import that runs back up a floor is still a dependency that runs
back up. The test reads the source with :mod:`ast`, so it checks the tree as written, not what one run imported.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

import vibrodrill

PACKAGE = Path(vibrodrill.__file__).resolve().parent
FLOORS = ("_core", "_version", "_support", "core", "analysis", "studies", "plotting", "paper", "cli")
#: The floor of each folder or root module; ``_version`` sits beside the extension (it imports nothing).
LEVEL = {name: i for i, name in enumerate(FLOORS)}
LEVEL["_version"] = LEVEL["_core"]
#: The root's own modules: the package's ``__init__`` gathers the entry points of every floor, ``__main__`` is the
#: CLI's.
ROOT_LEVEL = {"__init__": len(FLOORS), "__main__": LEVEL["cli"]}
#: Third-party libraries and the one place each may be imported from. pandas, xarray and dask are optional and
#: reach the package only through the one optional-import helper, which names the extra that installs them.
OWNERS = {
    "matplotlib": ("plotting",),
    "mpl_toolkits": ("plotting",),
    "pandas": ("_support.optional",),
    "xarray": ("_support.optional",),
    "dask": ("_support.optional",),
    "distributed": ("_support.optional",),
}


def _modules() -> list[Path]:
    return sorted(p for p in PACKAGE.rglob("*.py") if "__pycache__" not in p.parts)


def _dotted(path: Path) -> list[str]:
    parts = list(path.relative_to(PACKAGE).with_suffix("").parts)
    return parts[:-1] if parts[-1] == "__init__" else parts


def _imports(path: Path, where: Path | None = None) -> list[tuple[int, str, str | None]]:
    """(line, absolute module, imported name) of each import in ``path``, read as if the file lay at ``where``
    in the package (its own place by default); the name is None for ``import x``."""
    tree = ast.parse(path.read_text(), filename=str(path))
    where = where or path
    here = _dotted(where)
    package = here if where.name == "__init__.py" else here[:-1]
    found: list[tuple[int, str, str | None]] = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found.extend((node.lineno, alias.name, None) for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[: len(package) - (node.level - 1)]
                module = ".".join(["vibrodrill", *base, *([node.module] if node.module else [])])
            else:
                module = node.module or ""
            found.extend((node.lineno, module, alias.name) for alias in node.names)
    return found


def _floor(parts: list[str]) -> int:
    if not parts:
        return ROOT_LEVEL["__init__"]
    if len(parts) == 1 and parts[0] in ROOT_LEVEL:
        return ROOT_LEVEL[parts[0]]
    return LEVEL[parts[0]]


def _target_floor(module: str, name: str | None) -> int | None:
    """The floor of what an import brings in, or None for a module outside the package."""
    parts = module.split(".")
    if parts[0] != "vibrodrill":
        return None
    inside = parts[1:]
    if name is not None and not inside and name in LEVEL:  # ``from vibrodrill import _core``: a module
        inside = [name]
    if not inside:
        return ROOT_LEVEL["__init__"]
    return LEVEL[inside[0]]


def test_every_module_sits_on_a_known_floor():
    """A new folder or root module must be given its floor here before it can be checked."""
    unknown = []
    for path in _modules():
        parts = _dotted(path)
        top = parts[0] if parts else "__init__"
        if top not in LEVEL and top not in ROOT_LEVEL:
            unknown.append(str(path.relative_to(PACKAGE)))
    assert not unknown, f"modules on no floor: {unknown}"


@pytest.mark.parametrize("path", _modules(), ids=lambda p: str(p.relative_to(PACKAGE)))
def test_no_import_runs_back_up_a_floor(path):
    """Each import goes to the importer's own floor or one below it (the root's ``__init__`` may take any)."""
    here = _dotted(path)
    mine = _floor(here if path.name != "__init__.py" or here else [])
    if path.name == "__init__.py" and not here:
        return
    upward = []
    for line, module, name in _imports(path):
        theirs = _target_floor(module, name)
        if theirs is not None and theirs > mine:
            upward.append(f"line {line}: {module}" + (f" import {name}" if name else ""))
    assert not upward, f"{path.relative_to(PACKAGE)} imports from a floor above its own: {upward}"


@pytest.mark.parametrize("path", _modules(), ids=lambda p: str(p.relative_to(PACKAGE)))
def test_optional_and_plotting_libraries_are_imported_only_by_their_owner(path):
    """matplotlib only under plotting/; pandas, xarray and dask only through the optional-import helper."""
    dotted = ".".join(_dotted(path))
    strays = []
    for line, module, _name in _imports(path):
        owners = OWNERS.get(module.split(".")[0])
        if owners and not any(dotted == o or dotted.startswith(o + ".") for o in owners):
            strays.append(f"line {line}: {module}")
    assert not strays, f"{dotted} imports a library outside the layer that owns it: {strays}"


def test_the_checker_sees_an_upward_import(tmp_path):
    """The import reader resolves relative imports: a lazy ``from ..plotting import x`` in studies/ is upward."""
    src = tmp_path / "probe.py"
    src.write_text("def f():\n    from ..plotting.maps import regime_map\n")
    fake = PACKAGE / "studies" / "probe.py"
    found = [(m, n) for _, m, n in _imports(src, where=fake)]
    assert found == [("vibrodrill.plotting.maps", "regime_map")]
    assert _target_floor(*found[0]) > _floor(_dotted(fake))


#: The longest a function may be, its docstring excluded: a longer driver is written as its named steps.
MAX_FUNCTION_LINES = 80


def _function_lengths(path: Path) -> list[tuple[str, int, int]]:
    """(name, first line, lines without the docstring) of every function and method in ``path``."""
    tree = ast.parse(path.read_text(), filename=str(path))
    out = []
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            body = node.body
            first = body[0]
            doc = isinstance(first, ast.Expr) and isinstance(first.value, ast.Constant) and isinstance(
                first.value.value, str)
            docstring_lines = (first.end_lineno or first.lineno) - first.lineno + 1 if doc else 0
            out.append((node.name, node.lineno, (node.end_lineno or node.lineno) - node.lineno + 1 - docstring_lines))
    return out


@pytest.mark.parametrize("path", _modules(), ids=lambda p: str(p.relative_to(PACKAGE)))
def test_no_function_is_longer_than_its_named_steps_would_be(path):
    """No function over ``MAX_FUNCTION_LINES`` lines, its signature included and its docstring excluded."""
    long = [f"{name} (line {line}): {n} lines" for name, line, n in _function_lengths(path) if n > MAX_FUNCTION_LINES]
    assert not long, f"{path.relative_to(PACKAGE)}: {long}"


def test_the_length_rule_counts_a_long_body_and_not_its_docstring(tmp_path):
    """A function of 81 code lines is found; one of 10 code lines under a 100-line docstring is not."""
    src = tmp_path / "probe.py"
    doc = '    """' + "\n" * 100 + '    """\n'
    src.write_text("def long():\n" + "    x = 1\n" * 80 + "\n\ndef short():\n" + doc + "    y = 2\n" * 9)
    lengths = {name: n for name, _, n in _function_lengths(src)}
    assert lengths == {"long": 81, "short": 10}
