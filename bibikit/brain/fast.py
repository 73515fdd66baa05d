"""The compiled fast path: the kernel source of :mod:`bibikit.brain.kernel`, compiled by numba.

The kernel module is executed a second time under another name with numba's ``njit`` injected,
so the compiled and the interpreted path run one and the same source. Compiled code is cached
on disk (``cache=True``), so only the first run on a machine pays the compile time.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path
from types import ModuleType

_MODULE: ModuleType | None = None


def compiled_kernel() -> ModuleType:
    """The kernel module with every function compiled by numba (imports numba on first use).

    Raises:
        ImportError: when numba is not installed.
    """
    global _MODULE
    if _MODULE is None:
        import numba

        path = Path(__file__).with_name("kernel.py")
        spec = importlib.util.spec_from_file_location("bibikit.brain._kernel_numba", path)
        assert spec is not None and spec.loader is not None
        module = importlib.util.module_from_spec(spec)
        module._JIT_DECORATOR = numba.njit(cache=True)  # type: ignore[attr-defined]
        sys.modules[spec.name] = module  # numba's cache re-imports the module by name
        spec.loader.exec_module(module)
        _MODULE = module
    return _MODULE
