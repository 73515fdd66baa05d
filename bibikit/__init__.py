"""bibikit: declarative, fast and reproducible embodied spiking-network experiments."""

from __future__ import annotations

__version__ = "0.1.0"
