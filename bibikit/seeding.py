"""Named random streams derived from the one experiment seed.

Every random draw in bibikit comes from a stream made here. A stream is identified by a
dotted name (``brain.connectivity``, ``brain.input``, ``world``, ``tf.<name>``); its state
depends only on the seed and that name, so adding a component never shifts the draws of
the others.
"""

from __future__ import annotations

import hashlib

import numpy as np

MAX_SEED = 2**32 - 1


def check_seed(seed: object) -> int:
    """Return ``seed`` as an int, rejecting anything but an integer in [0, 2**32 - 1]."""
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
        raise TypeError(f"seed must be an integer, not {type(seed).__name__}")
    if not 0 <= int(seed) <= MAX_SEED:
        raise ValueError(f"seed must be in [0, {MAX_SEED}], got {seed}")
    return int(seed)


def _name_key(name: str) -> tuple[int, ...]:
    """A stable spawn key for a stream name: four 32-bit words of its sha256."""
    digest = hashlib.sha256(name.encode("utf-8")).digest()
    return tuple(int.from_bytes(digest[i : i + 4], "little") for i in range(0, 16, 4))


def stream(seed: int, name: str) -> np.random.Generator:
    """The generator for stream ``name`` of experiment seed ``seed``.

    Args:
        seed: the experiment seed (the ExD ``rngSeed``), 0 to 2**32 - 1.
        name: dotted stream name, e.g. ``"brain.connectivity"``.
    """
    if not name:
        raise ValueError("a stream needs a name")
    sequence = np.random.SeedSequence(check_seed(seed), spawn_key=_name_key(name))
    return np.random.Generator(np.random.PCG64(sequence))
