"""``python -m bibikit`` is the ``bibikit`` command."""

from bibikit.cli import main

main()
