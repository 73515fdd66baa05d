"""``bibikit validate``, ``convert``, ``schema`` and ``new``: commands that read or write specs
and run nothing (but ``validate --plan``, which compiles the spec as ``run`` would).

Only ``bibikit.spec`` is imported (inside the commands), so these start fast.
"""

from __future__ import annotations

import json
import sys
from argparse import ArgumentParser
from pathlib import Path

from bibikit.cli import command

SPEC_HELP = "An .exc, a .bibi, a YAML spec or an NRP-core simulation_config.json."


def _validate_arguments(parser: ArgumentParser) -> None:
    parser.add_argument("path", type=Path, help=SPEC_HELP)
    parser.add_argument("--format", default="text", help="Output: text or json [text].")
    parser.add_argument(
        "--plan", action="store_true",
        help="Then compile the valid spec and print what a run builds: the network with every "
        "device of its transfer functions. This runs the spec's Python (brain script, "
        "transfer-function files) under the restricted policy, as run does; without --plan, "
        "validate runs nothing.")


@command(_validate_arguments, "Check a spec and every file it references, running none of it.")
def validate(path: Path, format: str, plan: bool) -> int:
    """Check a spec (and the files it references) without running anything, and list the
    Python it would run (sha256 each) with the restricted policy's verdict, and its data
    files; with --plan, also print what a run of it would build.

    Exit 0 when valid (warnings allowed), 1 when invalid, 2 on a usage error.
    """
    from bibikit.errors import UserError
    from bibikit.spec.loader import check_spec_path, inspect

    if format not in ("text", "json"):
        raise UserError(f"unknown format '{format}'", hint="use text or json", exit_code=2)
    if plan and format == "json":
        raise UserError("--plan prints text", hint="leave out --format json", exit_code=2)
    check_spec_path(path)
    diagnostics, python, data = inspect(path)
    refusals = [d for entry in python for d in entry.refusals]
    errors = sum(d.severity == "error" for d in diagnostics)
    warnings = len(diagnostics) - errors + len(refusals)
    if format == "json":
        items = [d.as_dict() for d in diagnostics]
        for entry in python:
            items += [entry.as_dict(), *(d.as_dict() for d in entry.refusals)]
        items += [listed.as_dict() for listed in data]
        print(json.dumps(items, indent=2))
    else:
        for d in diagnostics:
            print(d.render())
        for entry in python:
            for d in (entry.listing(), *entry.refusals):
                print(d.render())
        for listed in data:
            print(listed.listing().render())
        verdict = "invalid" if errors else "valid"
        print(f"{path}: {verdict} ({errors} error(s), {warnings} warning(s))")
        if plan and not errors:
            from bibikit.runtime import compile_spec, describe
            from bibikit.spec import load

            print(describe(compile_spec(load(path))))
    return 1 if errors else 0


def _convert_arguments(parser: ArgumentParser) -> None:
    parser.add_argument("path", type=Path, help=SPEC_HELP)
    parser.add_argument("--to", help="Target spelling: yaml, xml or nrpcore (NRP-core's "
                        "simulation_config.json).")
    parser.add_argument("--out", type=Path, help="Output folder [the spec's folder].")
    parser.add_argument("--upgrade", action="store_true",
                        help="Rewrite the spec in place in the current format.")


@command(_convert_arguments, "Convert a spec between its XML, YAML and NRP-core spellings.")
def convert(path: Path, to: str | None, out: Path | None, upgrade: bool) -> None:
    """Convert a spec between the NRP XML and the YAML spelling, or an NRP-core config
    between YAML and NRP-core's JSON (lossless), or rewrite it in the current spec format
    (--upgrade)."""
    from bibikit.errors import UserError
    from bibikit.spec.convert import check_spelling
    from bibikit.spec.convert import convert as run_convert
    from bibikit.spec.convert import upgrade as run_upgrade

    if upgrade == (to is not None):
        raise UserError("give either --to yaml|xml|nrpcore or --upgrade", exit_code=2)
    if upgrade and out is not None:
        raise UserError("--upgrade rewrites the spec in place; --out goes with --to",
                        exit_code=2)
    written = run_upgrade(path) if upgrade else run_convert(path, check_spelling(to), out)
    for file in written:
        print(str(file))


def _schema_arguments(parser: ArgumentParser) -> None:
    parser.add_argument("--out", type=Path, help="Output folder [schemas/].")
    parser.add_argument("--check", action="store_true", help="Only check it is up to date.")


@command(_schema_arguments, "Write (or check) the JSON Schema of the YAML spelling.")
def schema(out: Path | None, check: bool) -> int:
    """Write (or check) the JSON Schema of the YAML spelling."""
    from bibikit.spec.schema import SCHEMA_FILE, default_dir, is_current, write_schema

    folder = out if out is not None else default_dir()
    if check:
        if is_current(folder):
            print(f"{folder / SCHEMA_FILE}: up to date")
            return 0
        print(f"{folder / SCHEMA_FILE}: stale; run 'bibikit schema'", file=sys.stderr)
        return 1
    print(str(write_schema(folder)))
    return 0


def _new_arguments(parser: ArgumentParser) -> None:
    parser.add_argument("folder", type=Path, help="The experiment folder to make (new or "
                        "empty).")
    parser.add_argument(
        "--template", default="balancer",
        help="balancer (the two-wheeled robot and the paper's 28 neurons, the reward left to "
        "write), husky (the NRP's Braitenberg Husky in the virtual room) or brain-only "
        "[balancer].")
    parser.add_argument("--format", default="yaml", help="Spelling: yaml or xml [yaml].")


@command(_new_arguments, "Make a runnable experiment folder from a template.")
def new(folder: Path, template: str, format: str) -> None:
    """Make a runnable experiment folder from a template bibikit ships."""
    from bibikit.spec.template import create

    written = create(folder, template, format)
    for file in written:
        print(str(file))
    print(f"next: bibikit validate {written[0]} && bibikit run {written[0]}")
