"""``bibikit run``, ``replay``, ``report`` and ``sweep``: commands that run experiments."""

from __future__ import annotations
