"""The CLI imports only the module of the command it runs, and shows usage errors plainly.

``bibikit.cli.COMMAND_MODULES`` says which module registers each command; these tests check it
against what the modules really register, so a new command cannot be left out of it.
"""

from __future__ import annotations

import subprocess
import sys
from importlib import import_module

from bibikit.cli import COMMAND_MODULES, COMMANDS

from .conftest import BALANCER

_CLI = "import sys; from bibikit.cli import main; sys.argv = ['bibikit', *sys.argv[1:]]; main()"


def _cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-c", _CLI, *args], capture_output=True, text=True, check=False
    )


def test_command_table_matches_the_registered_commands() -> None:
    for module in set(COMMAND_MODULES.values()):
        import_module(module)
    registered = {name: registered.module for name, registered in COMMANDS.items()}
    assert registered == COMMAND_MODULES


def test_validate_imports_only_the_spec_commands() -> None:
    probe = (
        "import sys\n"
        "from bibikit.cli import main\n"
        "sys.argv = ['bibikit', '--debug', 'validate', sys.argv[1]]\n"
        "try:\n    main()\nexcept SystemExit:\n    pass\n"
        "print('MODULES', *sorted(m for m in sys.modules if m.startswith('bibikit.cli.')))\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", probe, str(BALANCER / "balancer.yaml")],
        capture_output=True,
        text=True,
        check=False,
    )
    line = next(x for x in done.stdout.splitlines() if x.startswith("MODULES"))
    assert line.split()[1:] == ["bibikit.cli.spec_commands"]


def test_app_help_lists_every_command() -> None:
    done = _cli("--help")
    assert done.returncode == 0
    listing = done.stdout.split("Commands:\n")[1].split("\n\n")[0]
    listed = {line.split()[0] for line in listing.splitlines()}
    assert listed == set(COMMAND_MODULES)


def test_usage_errors_exit_2_without_a_traceback() -> None:
    for args in (
        ("validate",),
        ("validate", str(BALANCER / "balancer.yaml"), "--bogus"),
        ("valdate", "x.yaml"),
        (),
    ):
        done = _cli(*args)
        assert done.returncode == 2, args
        assert "Traceback" not in done.stderr, args
        assert "usage: bibikit" in done.stderr, args
