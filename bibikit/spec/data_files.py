"""Data files a spec declares for its transfer functions (``bibi.data_files``): CSV or ``.npy``.

Recorded numbers (a dopamine train, a trajectory, a lookup table) are data, not code: a spec
names them, the loader reads them like every spec file (inside the folder, size-capped,
hashed, attached to recordings) and checks them here without numpy (so ``bibikit validate``
stays fast), and a transfer function reads them with ``nrp.data(name)``
(:mod:`bibikit.tf.data`), which converts the checked bytes with :func:`to_numpy`.

The two formats, as strict as their readers:

* **CSV** (UTF-8): lines starting with ``#`` are comments (provenance), blank lines are
  skipped, the first other line names the columns (unique, comma-separated), every further
  line holds one number per column. ``nrp.data`` gives ``{column: 1-D float64 array}``.
* **NumPy** ``.npy`` (format 1.0 to 3.0, as ``np.save`` writes it): numbers only (bool,
  integer, float, complex dtypes; never objects, so never a pickle). ``nrp.data`` gives the
  array. Arrays are read-only: every transfer function of a run shares them.
"""

from __future__ import annotations

import ast
import hashlib
import math
import re
import struct
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from itertools import repeat
from typing import Any

from bibikit.spec.diagnostics import Diagnostic, Location, make

DATA_SUFFIXES = (".csv", ".npy")
NPY_MAGIC = b"\x93NUMPY"
NPY_MAX_HEADER = 10_000
"""Longest ``.npy`` header read (numpy's own default limit): a header is a short dict."""
_NPY_DESCR = re.compile(r"^[<>|=]?[biufc]\d+$")
_SKIPPED_LINE = re.compile(r"^\s*(?:#|$)", re.MULTILINE)
"""Finds a blank or comment line among a CSV's rows (it may also match where there is none,
which only sends the rows through the exact filter)."""


class DataFileError(Exception):
    """A data file is malformed: the message says why, ``line`` and ``column`` where."""

    def __init__(self, message: str, line: int = 1, column: int = 1) -> None:
        super().__init__(message)
        self.line = line
        self.column = column


def data_format(src: str) -> str | None:
    """``csv`` or ``npy`` by the file's suffix; None for any other."""
    lowered = src.lower()
    for suffix in DATA_SUFFIXES:
        if lowered.endswith(suffix):
            return suffix[1:]
    return None


@dataclass(frozen=True)
class CsvTable:
    """A checked CSV data file: its columns, in file order, each a list of numbers."""

    columns: dict[str, list[float]]

    @property
    def rows(self) -> int:
        """The number of data rows."""
        return len(next(iter(self.columns.values())))

    def summary(self) -> str:
        """What a listing says of it, e.g. ``CSV, 15000 rows, columns main, mult``."""
        return f"CSV, {self.rows} rows, columns {', '.join(self.columns)}"


@dataclass(frozen=True)
class NpyArray:
    """A checked ``.npy`` file's header: dtype string, shape, memory order."""

    descr: str
    shape: tuple[int, ...]
    fortran_order: bool

    def summary(self) -> str:
        """What a listing says of it, e.g. ``NumPy array, <f8, shape (3, 100)``."""
        return f"NumPy array, {self.descr}, shape {self.shape}"


def parse_csv(data: bytes) -> CsvTable:
    """Check a CSV data file and read its numbers: the rows converted by C loops over the
    whole text (a 15,000-row file in ~4 ms, where a Python loop over its lines took ~12);
    only when that fails are the rows walked, to locate the first bad one.

    Raises:
        DataFileError: located at the offending line and column.
    """
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as error:
        raise DataFileError(f"not UTF-8 text: {error.reason} at byte {error.start}") from None
    lines = text.splitlines()
    start = next((i for i, line in enumerate(lines) if line.strip()[:1] not in ("", "#")), None)
    if start is None:
        raise DataFileError("no header line naming the columns")
    names = _header(lines[start].split(","), start + 1)
    numbers: Sequence[int] = range(start + 2, len(lines) + 1)  # of the rows, 1-based
    body = lines[start + 1:]
    joined = "\n".join(body)
    if _SKIPPED_LINE.search(joined):  # blank lines or comments among the rows
        numbers = [n for n, line in zip(numbers, body, strict=True)
                   if line.strip()[:1] not in ("", "#")]
        body = [lines[n - 1] for n in numbers]
        joined = "\n".join(body)
    if not body:
        raise DataFileError("a header but no rows of numbers")
    try:
        if len(names) == 1:  # one number a line, no commas
            if "," in joined:
                raise ValueError
            values = list(map(float, body))
        else:
            if list(map(str.count, body, repeat(","))).count(len(names) - 1) != len(body):
                raise ValueError
            values = list(map(float, joined.replace("\n", ",").split(",")))
    except ValueError:
        raise _first_bad_row(zip(numbers, body, strict=True), names) from None
    columns = [values[index::len(names)] for index in range(len(names))]
    for column in columns:
        if not math.isfinite(sum(column)) and not all(map(math.isfinite, column)):
            row = next(i for i, v in enumerate(column) if not math.isfinite(v))
            raise _bad_value(body[row].split(","), names, numbers[row], "is not finite")
    return CsvTable(dict(zip(names, columns, strict=True)))


def _first_bad_row(rows: Iterable[tuple[int, str]], names: list[str]) -> DataFileError:
    """The error for the first row (line number, text) that does not hold one number per
    column."""
    for number, line in rows:
        fields = line.split(",")
        if len(fields) != len(names):
            return DataFileError(f"{len(fields)} values where the header names {len(names)} "
                                 f"columns ({', '.join(names)})", number, 1)
        try:
            list(map(float, fields))
        except ValueError:
            return _bad_value(fields, names, number, "is not a number")
    raise AssertionError("no bad row")  # the caller's conversion failed on one


def _starts(fields: list[str]) -> list[int]:
    """The column (1-based) where each comma-separated field of a line starts."""
    starts = [1]
    for field in fields[:-1]:
        starts.append(starts[-1] + len(field) + 1)
    return starts


def _header(fields: list[str], number: int) -> list[str]:
    names = [field.strip().strip('"') for field in fields]
    for index, (name, start) in enumerate(zip(names, _starts(fields), strict=True)):
        if not name:
            raise DataFileError("the header names an empty column", number, start)
        if name in names[:index]:
            raise DataFileError(f"the header names column '{name}' twice", number, start)
    return names


def _bad_value(fields: list[str], names: list[str], number: int, why: str) -> DataFileError:
    """The error for the first field of a line that is not a finite number."""
    for field, name, start in zip(fields, names, _starts(fields), strict=True):
        try:
            if math.isfinite(float(field)):
                continue
        except ValueError:
            pass
        return DataFileError(f"'{field.strip()}' in column '{name}' {why}", number, start)
    raise AssertionError("no bad value in the line")  # the caller found one


def parse_npy(data: bytes) -> NpyArray:
    """Check a ``.npy`` file: its header, a numeric dtype, and the size its shape says.

    Raises:
        DataFileError: saying what is wrong (at line 1: the format is binary).
    """
    if not data.startswith(NPY_MAGIC) or len(data) < 10:
        raise DataFileError("not a NumPy .npy file (it does not start with \\x93NUMPY)")
    major = data[6]
    if major not in (1, 2, 3) or data[7] != 0:
        raise DataFileError(f".npy format {major}.{data[7]} is not one of 1.0, 2.0, 3.0")
    size_bytes = 2 if major == 1 else 4
    start = 8 + size_bytes
    if len(data) < start:
        raise DataFileError("the .npy header is cut short")
    (length,) = struct.unpack("<H" if major == 1 else "<I", data[8:start])
    if length > NPY_MAX_HEADER or len(data) < start + length:
        raise DataFileError(f"the .npy header says it is {length} bytes long, which the file "
                            f"cannot hold (at most {NPY_MAX_HEADER})")
    header = data[start:start + length].decode("utf-8" if major == 3 else "latin1", "replace")
    try:
        fields = ast.literal_eval(header)
    except (ValueError, SyntaxError, MemoryError, RecursionError):
        raise DataFileError(f"the .npy header is not a Python literal: {header.strip()!r}"
                            ) from None
    if not isinstance(fields, dict) or set(fields) != {"descr", "fortran_order", "shape"}:
        raise DataFileError("the .npy header must be a dict of descr, fortran_order, shape")
    descr, order, shape = fields["descr"], fields["fortran_order"], fields["shape"]
    if not isinstance(descr, str) or not _NPY_DESCR.match(descr):
        raise DataFileError(f"dtype {descr!r} is not a number type (bool, int, uint, float, "
                            "complex): data files hold numbers, never objects")
    if not isinstance(order, bool) or not isinstance(shape, tuple) or not all(
            isinstance(n, int) and not isinstance(n, bool) and n >= 0 for n in shape):
        raise DataFileError("the .npy header's fortran_order or shape is malformed")
    expected = math.prod(shape) * int(descr.lstrip("<>|=")[1:])
    if len(data) - start - length != expected:
        raise DataFileError(f"shape {shape} of {descr} is {expected} bytes of data, the file "
                            f"holds {len(data) - start - length}")
    return NpyArray(descr, shape, order)


def parse(src: str, data: bytes) -> CsvTable | NpyArray:
    """Check a data file by its format (``src``'s suffix).

    Raises:
        DataFileError: when it is malformed or of another format.
    """
    kind = data_format(src)
    if kind == "csv":
        return parse_csv(data)
    if kind == "npy":
        return parse_npy(data)
    raise DataFileError(f"'{src}' is neither CSV (.csv) nor NumPy (.npy)")


def to_numpy(src: str, data: bytes) -> Any:
    """A data file as transfer functions read it: ``{column: array}`` (CSV) or an array
    (``.npy``), every array read-only.

    Raises:
        DataFileError: when it is malformed.
    """
    import io

    import numpy as np

    parsed = parse(src, data)
    if isinstance(parsed, CsvTable):
        out = {}
        for name, values in parsed.columns.items():
            array = np.array(values, dtype=np.float64)
            array.flags.writeable = False
            out[name] = array
        return out
    array = np.load(io.BytesIO(data), allow_pickle=False)
    array.flags.writeable = False
    return array


@dataclass(frozen=True)
class DataListing:
    """One declared data file as ``bibikit validate`` lists it.

    Args:
        name: the name transfer functions read it by.
        file: the file shown to the user.
        path: model path of its declaration.
        sha256: hex digest of its bytes.
        parsed: what its checks read.
    """

    name: str
    file: str
    path: str
    sha256: str
    parsed: CsvTable | NpyArray

    @classmethod
    def of(cls, name: str, file: str, path: str, data: bytes,
           parsed: CsvTable | NpyArray) -> DataListing:
        """The listing of a checked data file."""
        return cls(name, file, path, hashlib.sha256(data).hexdigest(), parsed)

    def listing(self) -> Diagnostic:
        """The ``info`` line ``bibikit validate`` prints for it."""
        return make(Location(self.file), self.path,
                    f"data file '{self.name}' ({self.parsed.summary()}), sha256 "
                    f"{self.sha256}: transfer functions read it as nrp.data('{self.name}')",
                    severity="info")

    def as_dict(self) -> dict[str, object]:
        """The JSON form: the listing's diagnostic keys plus ``data`` (name, format, sha256,
        and ``columns`` and ``rows`` of a CSV, ``dtype`` and ``shape`` of an array)."""
        if isinstance(self.parsed, CsvTable):
            shape: dict[str, object] = {"format": "csv", "columns": list(self.parsed.columns),
                                        "rows": self.parsed.rows}
        else:
            shape = {"format": "npy", "dtype": self.parsed.descr,
                     "shape": list(self.parsed.shape)}
        return {**self.listing().as_dict(),
                "data": {"name": self.name, "sha256": self.sha256, **shape}}
