"""The ``bibikit`` command line: parses arguments, calls the library, formats output.

Commands live in small modules by concern and register on the one typer ``app``. They import
heavy modules (pybullet, NEST, the runtime) inside the command functions, so ``bibikit
validate`` stays fast.
"""

from __future__ import annotations

import sys

import typer

from bibikit.errors import UserError

app = typer.Typer(
    name="bibikit",
    help="Declarative, reproducible embodied spiking-network experiments.",
    no_args_is_help=True,
    add_completion=False,
    rich_markup_mode=None,
    pretty_exceptions_enable=False,
)

_state = {"debug": False}


@app.callback()
def _root(
    debug: bool = typer.Option(False, "--debug", help="Show a Python traceback on errors."),
) -> None:
    _state["debug"] = debug


def debug_enabled() -> bool:
    """Whether ``--debug`` was given (tracebacks are shown only then)."""
    return _state["debug"] or "--debug" in sys.argv


def _register() -> None:
    from bibikit.cli import (  # noqa: F401  (importing registers the commands)
        experiment_commands,
        run_commands,
        spec_commands,
    )


def main() -> None:
    """Console entry point: run the app, rendering user errors without a traceback."""
    _register()
    try:
        # without standalone mode click returns the code of typer.Exit instead of exiting
        code = app(standalone_mode=False)
    except UserError as error:
        if debug_enabled():
            raise
        print(error.render(), file=sys.stderr)
        sys.exit(error.exit_code)
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        sys.exit(130)
    except typer.Exit as done:
        sys.exit(done.exit_code)
    except typer.Abort:
        sys.exit(130)
    except Exception as error:  # click usage errors
        import click

        if isinstance(error, click.ClickException):
            error.show()
            sys.exit(2 if isinstance(error, click.UsageError) else error.exit_code)
        raise
    sys.exit(code if isinstance(code, int) else 0)
