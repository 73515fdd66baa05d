"""The ``bibikit`` command line: parses arguments, calls the library, formats output.

Commands live in small modules by concern; each registers its functions with :func:`command`,
which also says how the command's arguments are parsed. The parser is the standard library's
argparse: a CLI framework's import (and, in recent typer, a pydantic adapter built per
parameter) cost ``bibikit validate`` a tenth of its 0.3 s budget. :func:`main` imports only the
module of the command being run (all of them for help or an unknown name), and the commands
import heavy modules (pybullet, NEST, the runtime) inside their functions, so ``bibikit
validate`` stays fast.
"""

from __future__ import annotations

import argparse
import atexit
import gc
import math
import os
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from importlib import import_module

from bibikit.errors import UserError

DESCRIPTION = "Declarative, reproducible embodied spiking-network experiments."
DEBUG_FLAG = "--debug"
DEBUG_HELP = "Show a Python traceback on errors."

COMMAND_GROUPS: dict[str, tuple[str, ...]] = {
    "bibikit.cli.spec_commands": ("validate", "convert", "schema", "new"),
    "bibikit.cli.run_commands": ("run", "replay", "weights"),
    "bibikit.cli.experiment_commands": ("sweep", "report"),
}
"""The commands each module registers (importing a module registers its commands)."""

COMMAND_MODULES = {name: module for module, names in COMMAND_GROUPS.items() for name in names}
"""The module that registers each command."""

BRIEF_COMMANDS = frozenset(COMMAND_GROUPS["bibikit.cli.spec_commands"])
"""Commands that read size-capped spec files and exit within a fraction of a second."""

Arguments = Callable[[argparse.ArgumentParser], None]
"""Adds a command's arguments to its parser; their ``dest`` names are the function's
parameters."""

Run = Callable[..., int | None]
"""A command's function: its exit code, or None for 0."""


@dataclass(frozen=True)
class Command:
    """One registered command: the function that runs it (its docstring is the command's
    help), what declares its arguments, and the line that lists it in ``bibikit --help``."""

    name: str
    run: Run
    arguments: Arguments
    summary: str

    @property
    def module(self) -> str:
        return self.run.__module__


COMMANDS: dict[str, Command] = {}
"""The registered commands, in registration order."""


def command(arguments: Arguments, summary: str) -> Callable[[Run], Run]:
    """Register the decorated function as the command of its name (``_`` spelled ``-``)."""

    def register_command(run: Run) -> Run:
        name = run.__name__.replace("_", "-")
        COMMANDS[name] = Command(name, run, arguments, summary)
        return run

    return register_command


def at_least(minimum: float, kind: type = int) -> Callable[[str], float]:
    """An argparse type: a number of ``kind`` no smaller than ``minimum``."""

    def parse(text: str) -> float:
        value = _number(text, kind)
        if value < minimum:
            raise argparse.ArgumentTypeError(f"{text} is smaller than {minimum}")
        return value

    return parse


def port_number(text: str) -> int:
    """An argparse type: a TCP port, 0 (any free one) to 65535."""
    value = _number(text, int)
    if not 0 <= value <= 65535:
        raise argparse.ArgumentTypeError(f"{text} is not a port (0 to 65535)")
    return value


def _number(text: str, kind: type) -> float:
    try:
        value = kind(text)
    except ValueError:
        value = None
    if value is None or not math.isfinite(value):
        what = "an integer" if kind is int else "a finite number"
        raise argparse.ArgumentTypeError(f"{text!r} is not {what}")
    return value


def _docstring(run: Callable[..., object]) -> str:
    """The function's docstring without its source indentation."""
    lines = (run.__doc__ or "").strip().splitlines()
    indent = min((len(x) - len(x.lstrip()) for x in lines[1:] if x.strip()), default=0)
    return "\n".join([lines[0], *(x[indent:] for x in lines[1:])]) if lines else ""


_state = {"debug": False}


def debug_enabled() -> bool:
    """Whether ``--debug`` was given (tracebacks are shown only then)."""
    return _state["debug"]


def register(argv: Sequence[str]) -> str | None:
    """Register the command ``argv`` names (its first word after any ``--debug``) and return
    its name, or register every command and return None: the app's help and its usage errors
    list them all."""
    words = [arg for arg in argv if arg != DEBUG_FLAG]
    if words and words[0] in COMMAND_MODULES:
        import_module(COMMAND_MODULES[words[0]])
        return words[0]
    for module in COMMAND_GROUPS:
        import_module(module)
    return None


def build_parser() -> argparse.ArgumentParser:
    """The parser of the registered commands."""
    width = max((len(name) for name in COMMANDS), default=0)
    listing = "\n".join(f"  {name:<{width}}  {c.summary}" for name, c in COMMANDS.items())
    parser = argparse.ArgumentParser(
        prog="bibikit", usage="bibikit [--debug] COMMAND [ARGS]...",
        description=f"{DESCRIPTION}\n\nCommands:\n{listing}\n\n"
                    "Run 'bibikit COMMAND --help' for a command's arguments.",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument(DEBUG_FLAG, action="store_true", help=DEBUG_HELP)
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", help=argparse.SUPPRESS)
    for name, registered in COMMANDS.items():
        sub = commands.add_parser(name, prog=f"bibikit {name}",
                                  description=_docstring(registered.run),
                                  formatter_class=argparse.RawDescriptionHelpFormatter)
        registered.arguments(sub)
    return parser


def main() -> None:
    """Console entry point: run the command, rendering user errors without a traceback."""
    # The cyclic collector's passes over the objects imports make (pydantic's tables) cost a
    # brief command ~10 ms, and at exit the interpreter runs one more over the whole heap
    # (~40 ms): brief commands make no garbage worth them, and freezing the heap at exit
    # skips the last pass for every command (the process is ending).
    atexit.register(gc.freeze)
    argv = sys.argv[1:]
    _state["debug"] = DEBUG_FLAG in argv
    brief = register(argv) in BRIEF_COMMANDS
    if brief:
        gc.disable()
        # pydantic looks for plugins (observability hooks) among the entry points of every
        # installed distribution when it builds its first validator; a brief command
        # validates only bibikit's own spec models, so it says there are none (pydantic's
        # documented switch; a user's own setting wins)
        os.environ.setdefault("PYDANTIC_DISABLE_PLUGINS", "__all__")
    try:
        code = _run([arg for arg in argv if arg != DEBUG_FLAG])
    finally:
        if brief:  # frozen first, or the next pass would scan all the command allocated
            gc.freeze()
            gc.enable()
    sys.exit(code)


def _run(argv: list[str]) -> int:
    """Parse ``argv`` and run its command: its exit code (2 for a usage error, from argparse
    itself; 130 when interrupted)."""
    parser = build_parser()
    if not argv:
        parser.print_help(sys.stderr)
        return 2
    arguments = vars(parser.parse_args(argv))
    arguments.pop(DEBUG_FLAG.lstrip("-"))
    try:
        return COMMANDS[arguments.pop("command")].run(**arguments) or 0
    except UserError as error:
        if debug_enabled():
            raise
        print(error.render(), file=sys.stderr)
        return error.exit_code
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
