"""The direction of imports between layers (STYLE §1), checked on the source with ast."""

import ast
import subprocess
import sys
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "src" / "inducedgait"
CORE = {"model", "equations", "induced", "inverse", "kinematics", "power", "events", "muscles"}
# Layer rank: a module may import modules of its own or a lower rank, never a higher one.
RANK = {
    "errors": 0,
    **dict.fromkeys(CORE, 1),
    "io": 2,
    "pipeline": 3,
    "validation": 3,
    "summary": 3,
    "plots": 4,
    "report": 5,
    "cli": 6,
    "batch": 6,
    "arguments": 6,
}
THIRD_PARTY_OF_CORE = {"numpy", "scipy"}


def layer(module: str) -> str:
    """'inducedgait.io.csv' -> 'io'; 'inducedgait.kinematics' -> 'kinematics'."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else "__init__"


def imports(path: Path, source: str | None = None) -> list[tuple[str, int]]:
    """Absolute module names that a file (or ``source`` standing at ``path``) imports."""
    package = list(path.relative_to(PACKAGE.parent).with_suffix("").parts[:-1])
    found = []
    text = path.read_text() if source is None else source
    for node in ast.walk(ast.parse(text, str(path))):
        if isinstance(node, ast.Import):
            found += [(alias.name, node.lineno) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[: len(package) - node.level + 1]
                name = ".".join([*base, node.module] if node.module else base)
                if node.module is None:
                    found += [(f"{name}.{alias.name}", node.lineno) for alias in node.names]
                    continue
            else:
                name = node.module
            found.append((name, node.lineno))
    return found


MODULES = sorted(p for p in PACKAGE.rglob("*.py") if p.name != "__init__.py" or p.parent != PACKAGE)


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_no_import_points_back_up_the_layers(path):
    own = layer("inducedgait." + ".".join(path.relative_to(PACKAGE).with_suffix("").parts))
    if own == "__init__":
        pytest.skip("the package __init__ re-exports the public API")
    for name, line in imports(path):
        top = name.split(".")[0]
        if top == "inducedgait":
            target = layer(name)
            assert RANK[target] <= RANK[own], f"{path.name}:{line} imports {name} ({target})"
        elif own in CORE:
            standard = top in sys.stdlib_module_names or top == "__future__"
            assert standard or top in THIRD_PARTY_OF_CORE, f"{path.name}:{line} imports {name}"


def test_the_checker_resolves_relative_imports():
    # The test above must be able to fail: a core module importing the pipeline is seen as such.
    names = [name for name, _ in imports(PACKAGE / "induced.py", "from .pipeline import x\n")]
    assert names == ["inducedgait.pipeline"]
    names = [name for name, _ in imports(PACKAGE / "io" / "csv.py", "from ..model import x\n")]
    assert names == ["inducedgait.model"]


def test_import_loads_no_plotting_or_dask_and_touches_no_user_file(tmp_path):
    code = (
        "import sys, builtins, pathlib\n"
        "opened = []\n"
        "real_open = builtins.open\n"
        "builtins.open = lambda f, *a, **k: (opened.append(f), real_open(f, *a, **k))[1]\n"
        "import inducedgait\n"
        "heavy = [m for m in ('matplotlib', 'dask', 'distributed') if m in sys.modules]\n"
        "here = pathlib.Path.cwd().resolve()\n"
        "mine = [f for f in opened if here in pathlib.Path(str(f)).resolve().parents]\n"
        "print(heavy, mine)\n"
    )
    output = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=tmp_path
    ).stdout.strip()
    assert output == "[] []"
    assert list(tmp_path.iterdir()) == []
