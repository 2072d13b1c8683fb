"""Docstrings (numpydoc, units) and the README's code (run as a user would)."""

import importlib
import inspect
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest
from numpydoc.validate import validate

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "src" / "inducedgait"
IGNORED = {"ES01", "SA01"}  # extended summary and See Also are optional
MODULES = sorted(
    ".".join(("inducedgait", *p.relative_to(PACKAGE).with_suffix("").parts)).removesuffix(
        ".__init__"
    )
    for p in PACKAGE.rglob("*.py")
)
PHYSICAL_TYPE = re.compile(r"\b(ndarray|float)\b")
NOT_PHYSICAL = re.compile(r"\bof (bool|int|str)\b")


def public_names():
    for module_name in MODULES:
        module = importlib.import_module(module_name)
        for name in getattr(module, "__all__", []):
            value = getattr(module, name)
            if inspect.isfunction(value) or inspect.isclass(value):
                if value.__module__ == module_name:
                    yield f"{module_name}.{name}"


@pytest.mark.parametrize("name", sorted(set(public_names())))
def test_public_docstrings_pass_numpydoc_validation(name):
    report = validate(name)
    errors = [(code, message) for code, message in report["errors"] if code not in IGNORED]
    assert errors == []


def documented_entries(name):
    module_name, attribute = name.rsplit(".", 1)
    value = getattr(importlib.import_module(module_name), attribute)
    from numpydoc.docscrape import ClassDoc, FunctionDoc

    doc = ClassDoc(value) if inspect.isclass(value) else FunctionDoc(value)
    for section in ("Parameters", "Returns"):
        yield from doc[section]


@pytest.mark.parametrize("name", sorted(set(public_names())))
def test_physical_entries_state_their_units(name):
    missing = [
        entry.name or entry.type
        for entry in documented_entries(name)
        if PHYSICAL_TYPE.search(entry.type)
        and not NOT_PHYSICAL.search(entry.type)
        and "Units:" not in " ".join(entry.desc)
    ]
    assert missing == []


def readme_blocks(language):
    text = (ROOT / "README.md").read_text()
    return re.findall(rf"```{language}\n(.*?)```", text, flags=re.S)


def test_readme_python_blocks_run(tmp_path, monkeypatch):
    blocks = readme_blocks("python")
    assert blocks, "the README shows no Python"
    monkeypatch.chdir(tmp_path)
    namespace = {}
    for block in blocks:
        exec(compile(block, "README.md", "exec"), namespace)


def readme_sessions():
    """Each shell block's ``inducedgait …`` lines, to run one after the other in one folder."""
    sessions = []
    for block in readme_blocks("(?:bash|sh|console)"):
        lines = [line.strip().removeprefix("$ ") for line in block.splitlines()]
        commands = [line for line in lines if line.startswith("inducedgait ")]
        if commands:
            sessions.append(commands)
    return sessions


@pytest.mark.parametrize("session", readme_sessions(), ids=lambda s: s[0])
def test_readme_commands_run(session, tmp_path):
    executable = Path(sys.executable).with_name("inducedgait")
    for command in session:
        words = shlex.split(command)
        if any(w.startswith("../shared") for w in words) and not (ROOT.parent / "shared").is_dir():
            pytest.skip("needs ../shared")
        words = [str((ROOT / w).resolve()) if w.startswith("../") else w for w in words]
        result = subprocess.run(
            [str(executable), *words[1:]], cwd=tmp_path, capture_output=True, text=True, timeout=300
        )
        assert result.returncode == 0, f"{command}: {result.stderr}"
