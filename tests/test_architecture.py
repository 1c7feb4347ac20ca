"""The dependency rule of docs/architecture.md, checked against the real import graph.

import-linter reads the contracts in pyproject.toml (layers, the core's forbidden imports, no
cycles between cbr's sub-packages); a copy of the tree with one violating import shows the check
can fail. And the flat core modules name no registered plugin, no dataset generator and no label
of the bundled library outside comments.
"""

from __future__ import annotations

import ast
import re
import shutil
import subprocess
import sys
from pathlib import Path

import yaml

from cbr.registry import REUSERS, SELECTORS, STRATEGIES, available

REPO = Path(__file__).resolve().parent.parent
LINT = Path(sys.executable).with_name("lint-imports")


def _lint(root: Path) -> subprocess.CompletedProcess:
    return subprocess.run([str(LINT), "--no-cache"], cwd=root, capture_output=True, text=True,
                          env={"PYTHONPATH": str(root), "PATH": "/usr/bin:/bin"})


def test_the_import_contracts_hold():
    out = _lint(REPO)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "0 broken" in out.stdout


def test_a_core_module_importing_a_strategy_breaks_the_contracts(tmp_path):
    for part in ("cbr", "strategies", "meta", "configs"):
        shutil.copytree(REPO / part, tmp_path / part, ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copy(REPO / "pyproject.toml", tmp_path)
    fusion = tmp_path / "cbr" / "fusion.py"
    fusion.write_text(fusion.read_text() + "\nimport strategies.fractal  # noqa\n")
    out = _lint(tmp_path)
    assert out.returncode != 0 and "BROKEN" in out.stdout
    assert "cbr.fusion -> strategies.fractal" in out.stdout


def _code_lines(path: Path) -> list[tuple[int, str]]:
    """Lines of a module outside comments (docstrings count: they are read as documentation)."""
    return [(i, line) for i, line in enumerate(path.read_text().splitlines(), 1)
            if line.strip() and not line.lstrip().startswith("#")]


def test_the_core_names_no_plugin_dataset_or_label():
    names = set(available(STRATEGIES)) | set(available(SELECTORS)) | set(available(REUSERS))
    names -= {"rules", "learned"}          # plain words a docstring may use in their own sense
    names |= {p.stem for p in (REPO / "cbr" / "datasets").glob("*.py") if p.stem != "__init__"}
    manifest = yaml.safe_load((REPO / "cases" / "tabletop" / "cases.yaml").read_text())
    names |= {c["label"] for c in manifest["cases"]}
    pattern = re.compile("|".join(re.escape(n) for n in sorted(names, key=len, reverse=True)))
    found = [f"{f.name}:{i}: {pattern.search(line).group(0)}"
             for f in sorted((REPO / "cbr").glob("*.py")) for i, line in _code_lines(f)
             if pattern.search(line)]
    assert found == []


def test_the_core_imports_no_plugin_package():
    for f in sorted((REPO / "cbr").glob("*.py")):
        for node in ast.walk(ast.parse(f.read_text())):
            mods = [a.name for a in node.names] if isinstance(node, ast.Import) else \
                [node.module] if isinstance(node, ast.ImportFrom) and node.module else []
            assert not [m for m in mods if m.split(".")[0] in ("strategies", "meta")], f
