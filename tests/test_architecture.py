"""The dependency rule of docs/architecture.md, checked against the real import graph.

import-linter reads the contracts in pyproject.toml (layers, the core's forbidden imports, no
cycles between cbr's sub-packages, strategy plugins independent of each other, meta importing no
plugin, no cycles inside any of cbr's packages); copies of the tree with one violating import show
the checks can fail. And the flat core modules name no registered plugin, no dataset generator
and no label of the bundled library outside comments.
"""

from __future__ import annotations

import ast
import re
import shutil
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest
import yaml

from cbr.registry import REUSERS, SELECTORS, STRATEGIES, available

REPO = Path(__file__).resolve().parent.parent
LINT = Path(sys.executable).with_name("lint-imports")
# the sub-packages of cbr above the core (the layers contract orders them) and the strategy
# modules that the plugins share (the only ones a plugin or meta may import)
ABOVE_CORE = {"cbr.cli", "cbr.service", "cbr.bench", "cbr.visualisation", "cbr.evaluation",
              "cbr.datasets", "cbr.meta", "cbr.strategies", "cbr.configs"}
SHARED_STRATEGY_MODULES = {"cbr.strategies.sift", "cbr.strategies.registration", "cbr.strategies.photometric",
                           "cbr.strategies.figures", "cbr.strategies.change"}


def _lint(root: Path) -> subprocess.CompletedProcess:
    return subprocess.run([str(LINT), "--no-cache"], cwd=root, capture_output=True, text=True,
                          env={"PYTHONPATH": str(root), "PATH": "/usr/bin:/bin"})


def test_the_import_contracts_hold():
    out = _lint(REPO)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "0 broken" in out.stdout


def _lint_with(tmp_path: Path, module: str, line: str) -> subprocess.CompletedProcess:
    """lint-imports on a copy of the tree whose ``module`` (a path) ends with ``line``."""
    shutil.copytree(REPO / "cbr", tmp_path / "cbr", ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copy(REPO / "pyproject.toml", tmp_path)
    path = tmp_path / module
    path.write_text(path.read_text() + f"\n{line}  # noqa\n")
    return _lint(tmp_path)


def test_a_core_module_importing_a_strategy_breaks_the_contracts(tmp_path):
    out = _lint_with(tmp_path, "cbr/fusion.py", "import cbr.strategies.fractal")
    assert out.returncode != 0 and "BROKEN" in out.stdout
    assert "cbr.fusion -> cbr.strategies.fractal" in out.stdout


@pytest.mark.parametrize("module, line, contract, shown", [
    ("cbr/strategies/change_flow.py", "from cbr.strategies.fractal import register_translation",
     "The strategy plugins are independent of each other", "cbr.strategies.change_flow -> cbr.strategies.fractal"),
    ("cbr/meta/signals.py", "from cbr.strategies.sift_matching import SiftMatchingStrategy",
     "meta imports no strategy plugin", "cbr.meta.signals -> cbr.strategies.sift_matching"),
    ("cbr/meta/learn.py", "from cbr.meta.selectors import LearnedSelector",
     "No import cycles in cbr, between or inside its packages", "allowed in cbr.meta."),
], ids=["plugin-imports-plugin", "meta-imports-plugin", "meta-cycle"])
def test_a_plugin_or_meta_import_that_couples_them_breaks_its_contract(tmp_path, module, line,
                                                                         contract, shown):
    """The imports this layout removed, put back one at a time: each breaks its contract."""
    out = _lint_with(tmp_path, module, line)
    assert out.returncode != 0 and f"{contract} BROKEN" in out.stdout, out.stdout
    assert shown in out.stdout and "1 broken" in out.stdout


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
            assert not [m for m in mods if m.split(".")[1:2] in (["strategies"], ["meta"])], f


def _contract(name_start: str) -> dict:
    doc = tomllib.loads((REPO / "pyproject.toml").read_text())
    return next(c for c in doc["tool"]["importlinter"]["contracts"] if c["name"].startswith(name_start))


def test_the_contracts_name_every_module_they_should():
    """A contract lists modules by name, so a new one would escape it: every flat core module is
    in the core's contract, every strategies/ module is a plugin (what an entry point names) or
    one of the shared modules, and the plugins are exactly those the two plugin contracts hold."""
    core = {f"cbr.{p.stem}" for p in (REPO / "cbr").glob("*.py") if p.stem != "__init__"}
    core |= {f"cbr.{p.parent.name}" for p in (REPO / "cbr").glob("*/__init__.py")} - ABOVE_CORE
    assert set(_contract("The core imports no plugin")["source_modules"]) == core
    doc = tomllib.loads((REPO / "pyproject.toml").read_text())
    targets = [v.split(":")[0] for group in doc["project"]["entry-points"].values() for v in group.values()]
    plugins = {t for t in targets if t.startswith("cbr.strategies.")}
    assert set(_contract("The strategy plugins are independent")["modules"]) == plugins
    assert set(_contract("meta imports no strategy plugin")["forbidden_modules"]) == plugins
    modules = {f"cbr.strategies.{p.stem}" for p in (REPO / "cbr" / "strategies").glob("*.py") if p.stem != "__init__"}
    modules |= {f"cbr.strategies.{p.parent.name}" for p in (REPO / "cbr" / "strategies").glob("*/__init__.py")}
    assert modules - plugins == SHARED_STRATEGY_MODULES
