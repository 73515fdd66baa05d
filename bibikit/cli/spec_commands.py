"""``bibikit validate``, ``convert`` and ``schema``: commands that read specs and run nothing."""

from __future__ import annotations
