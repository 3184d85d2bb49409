"""The start of ``tire2d`` is cheap (issue 14: ``tire2d sidewall --pressure-bar 2 --json`` in
under 1 s): building the parser and running ``sidewall`` import no scipy, and the lazily
imported public names of ``tire2d_core`` and ``tire2d_core.fe`` all resolve.

The imports are checked in a fresh interpreter (this one has imported everything already);
the timing itself is in benchmarks/bench_sidewall.py, not here.
"""

from __future__ import annotations

import importlib
import json
import subprocess
import sys

import pytest

import tire2d_core
import tire2d_core.dynamics
import tire2d_core.fe

#: Modules the sidewall command must not load: the solver's scipy.fft and scipy.optimize,
#: and any scipy at all (every scipy subpackage imports scipy._lib._array_api, which walks
#: numpy's namespace and so imports numpy.f2py: about 0.3 s of the old start).
HEAVY = ("scipy", "scipy.fft", "scipy.optimize", "scipy.sparse", "numpy.f2py")

PROBE = """
import json, sys
{code}
print(json.dumps(sorted(m for m in sys.modules if m.split(".")[0] == "scipy"
                        or m.startswith("numpy.f2py"))))
"""


def _loaded_heavy(code: str) -> tuple[list[str], str]:
    """Heavy modules loaded in a fresh interpreter after ``code``, and what it printed."""
    run = subprocess.run(
        [sys.executable, "-c", PROBE.format(code=code)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert run.returncode == 0, run.stderr
    *printed, last = run.stdout.strip().splitlines()
    return json.loads(last), "\n".join(printed)


@pytest.mark.parametrize(
    "code",
    ["import tire2d_core", "from tire2d_core.cli import build_parser; build_parser()"],
)
def test_importing_the_package_and_the_cli_loads_no_scipy(code):
    loaded, _ = _loaded_heavy(code)
    assert not [m for m in loaded if m in HEAVY], loaded


def test_the_sidewall_command_loads_no_scipy():
    code = (
        "from tire2d_core.cli import main\n"
        "code = main(['sidewall', '--pressure-bar', '2', '--json'])\n"
        "assert code == 0, code"
    )
    loaded, out = _loaded_heavy(code)
    assert json.loads(out)["F_p"] == pytest.approx(8125.0)  # the command ran: (2.1.7)
    assert not [m for m in loaded if m in HEAVY], loaded


def test_the_probe_sees_scipy_when_it_is_imported():
    """The check above can fail: a command that does solve loads the solver's scipy."""
    loaded, _ = _loaded_heavy(
        "from tire2d_core.cli import main\nmain(['solve', '--theta-L-deg', '5', '--json'])"
    )
    assert {"scipy.fft", "scipy.optimize", "numpy.f2py"} <= set(loaded)


@pytest.mark.parametrize(
    "package", [tire2d_core, tire2d_core.fe, tire2d_core.dynamics], ids=lambda p: p.__name__
)
def test_every_public_name_resolves(package):
    for name in package.__all__:
        value = getattr(package, name)
        home = getattr(value, "__module__", None)
        if isinstance(home, str):  # a class or function: defined inside the package
            assert home.startswith(package.__name__ + "."), (name, home)
            assert getattr(importlib.import_module(home), name) is value
    assert set(package.__all__) <= set(dir(package))
    with pytest.raises(AttributeError, match="no attribute 'not_a_name'"):
        package.not_a_name  # noqa: B018


def test_star_import_and_from_import_in_a_fresh_interpreter():
    code = (
        "ns = {}\n"
        "exec('from tire2d_core import *', ns)\n"
        "import tire2d_core\n"
        "assert sorted(k for k in ns if not k.startswith('__')) == sorted(tire2d_core.__all__)\n"
        "from tire2d_core import preset, solve\n"
        "print(solve(preset('thesis-2bar'), theta_L_deg=10.0).load)"
    )
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    load = float(run.stdout)
    from tire2d_core.model.solver import solve

    assert load == solve(tire2d_core.preset("thesis-2bar"), theta_L_deg=10.0).load
