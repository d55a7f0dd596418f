"""results.csv: one tidy row per run, read back for resumption and rewritten atomically in grid order.

Columns: the key (task, specs, robots, seed, steps, then the swept parameters), `team`, the diversity
columns, then every metric in name order. Values are stored as text in one canonical form, so a file
read and written again is byte-identical.
"""

from __future__ import annotations

import csv
import io
from collections.abc import Mapping, Sequence
from pathlib import Path

from ..diagnostics import UsageError
from ..fileio import write_atomically
from .grid import format_value

KEY_COLUMNS = ("task", "specs", "robots", "seed", "steps")
# what identifies a run for resumption (with the parameters): the spec's content, not its path text
RUN_KEY_COLUMNS = ("task", "robots", "seed", "steps", "spec_sha256", "fsmlang")
# after the key, before the metrics
LEAD_COLUMNS = ("team", "diversity_of", "social_entropy", "social_entropy_uniform", "occupancy_entropy",
                "caste_entropy")
# where each run ran (runner.platform_columns), last: a study says where its floats were computed
PLATFORM_COLUMNS = ("platform_cpu", "platform_machine", "platform_python", "platform_libc",
                    "platform_numpy", "platform_numpy_simd", "platform_numba")
RESULTS_NAME = "results.csv"

Row = dict[str, str]


def read_rows(path: Path) -> tuple[list[str], list[Row]]:
    """(header, rows) of an existing results.csv; ([], []) when there is none."""
    if not path.exists():
        return [], []
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as e:
        raise UsageError(f"{path}: cannot read the results to resume from ({e})") from None
    reader = csv.DictReader(io.StringIO(text))
    header = list(reader.fieldnames or [])
    missing = [c for c in KEY_COLUMNS if c not in header]
    if header and missing:
        raise UsageError(f"{path}: not a sweep results file (no column {', '.join(missing)}); "
                         f"choose another --out or remove it")
    rows = []
    for line, row in enumerate(reader, start=2):
        if None in row or any(v is None for v in row.values()):
            raise UsageError(f"{path}:{line}: row has {'more' if None in row else 'fewer'} "
                             f"fields than the header")
        rows.append(dict(row))
    return header, rows


def row_text(row: Mapping[str, object]) -> Row:
    """A run's row with every value in its canonical text form."""
    return {k: format_value(v) for k, v in row.items()}


def ordered_columns(rows: Sequence[Mapping[str, str]], param_names: Sequence[str],
                    header: Sequence[str] = ()) -> list[str]:
    """The existing header, then new columns: key, parameters (grid order), lead, the metrics
    sorted, the platform."""
    seen = {c for r in rows for c in r}
    fixed = [c for c in (*KEY_COLUMNS, "spec_sha256", "fsmlang", *param_names, *LEAD_COLUMNS)
             if c in seen or c in KEY_COLUMNS]
    platform = [c for c in PLATFORM_COLUMNS if c in seen]
    fresh = fixed + sorted(seen - set(fixed) - set(platform)) + platform
    return list(header) + [c for c in fresh if c not in header]


def write_rows(path: Path, rows: Sequence[Mapping[str, str]], param_names: Sequence[str],
               header: Sequence[str] = ()) -> None:
    """Rewrite results.csv with `rows` in the order given (a temp file and a rename).

    Columns keep the order of `header` (the file's before this sweep), so a rerun changes no byte.
    """
    columns = ordered_columns(rows, param_names, header)
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=columns, lineterminator="\n", restval="")
    writer.writeheader()
    for row in rows:
        writer.writerow({c: row.get(c, "") for c in columns})
    write_atomically(path, buf.getvalue())
