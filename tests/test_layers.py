"""The layer contracts of pyproject.toml (docs/architecture.md) hold, and can fail.

`lint-imports` (import-linter) reads the contracts from pyproject.toml; it runs here in a
subprocess so that the second test can point it at a copy of the tree with one wrong import.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
LINT = "import sys; from importlinter.cli import lint_imports; sys.exit(lint_imports())"


def _lint(tree: Path) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-c", LINT],
        cwd=tree,
        env={"PYTHONPATH": str(tree), "PATH": "/usr/bin:/bin"},
        capture_output=True,
        text=True,
        timeout=120,
    )


def test_layer_contracts_kept():
    run = _lint(ROOT)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "0 broken" in run.stdout


@pytest.mark.parametrize(
    ("module", "wrong_import", "contract"),
    [
        ("tire2d_core/model/ring.py", "import tire2d_core.studies.fit", "Layers"),
        ("tire2d_core/studies/fit.py", "import tire2d_core.fe.solve", "Layers"),
        ("tire2d_core/fe/solve.py", "import tire2d_core.dynamics.ring", "Layers"),
        ("tire2d_core/dynamics/ring.py", "import tire2d_core.cli.options", "Layers"),
        ("tire2d_core/model/solver.py", "import panel", "imports no UI"),
        ("app/tabs/fit.py", "import app.tabs.sensitivity", "tabs do not import each other"),
        ("app/tabs/design.py", "from . import fe_check", "tabs do not import each other"),
        ("app/plots/fit.py", "import app.tabs.fit", "import no tab"),
        ("app/page/sidebar.py", "from ..tabs import design", "import no tab"),
        ("app/tabs/sidewall.py", "import app.serve.server", "nothing imports serving"),
        ("app/state.py", "import app.main", "nothing imports serving"),
        ("app/units.py", "import app.state", "serving over the dashboard"),
        ("app/page/url.py", "import app.dashboard", "serving over the dashboard"),
    ],
)
def test_a_wrong_import_breaks_a_contract(tmp_path, module, wrong_import, contract):
    tree = tmp_path / "tree"
    tree.mkdir()
    shutil.copy(ROOT / "pyproject.toml", tree)
    for package in ("tire2d_core", "app"):
        shutil.copytree(ROOT / package, tree / package, ignore=shutil.ignore_patterns("*.pyc"))
    target = tree / module
    target.write_text(target.read_text() + f"\n{wrong_import}\n")
    run = _lint(tree)
    assert run.returncode != 0
    broken = [line for line in run.stdout.splitlines() if line.endswith("BROKEN")]
    assert any(contract in line for line in broken), run.stdout
