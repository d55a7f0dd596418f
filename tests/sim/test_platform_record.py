"""Every metrics.json and every results.csv row says where it was computed (docs/simulator.md,
"Reproducibility"): CPU model, numpy and its SIMD targets, Python, libc, numba, fsmlang."""

import csv
import json
import platform
from pathlib import Path

import numpy as np

from fsmlang._version import __version__
from fsmlang.experiments import run_sweep
from fsmlang.experiments.cluster import in_process
from fsmlang.provenance import platform_record
from fsmlang.sim import run_simulation

HOM = str(Path(__file__).resolve().parents[2] / "specs" / "hom_for.fsp")
FIELDS = {"cpu", "machine", "python", "libc", "numpy", "numpy_simd", "numba", "fsmlang"}


def test_the_record_names_this_process_s_platform_and_is_taken_once():
    record = platform_record()
    assert set(record) == FIELDS and all(isinstance(v, str) and v for v in record.values())
    assert (record["numpy"], record["python"], record["fsmlang"]) == (
        np.__version__, platform.python_version(), __version__)
    baseline = np.show_config(mode="dicts")["SIMD Extensions"]["baseline"]
    assert record["numpy_simd"].startswith("baseline " + " ".join(baseline))
    assert platform_record() is record  # cached: a sweep asks once per run


def test_metrics_json_records_the_platform(tmp_path):
    printed = run_simulation("foraging", spec=HOM, robots=2, steps=20, seed=1, out_dir=tmp_path)
    written = json.loads((tmp_path / "metrics.json").read_text())
    assert written.pop("platform") == platform_record()
    assert written == printed  # the metrics themselves are the ones returned


def test_every_results_csv_row_records_the_platform(tmp_path):
    run_sweep("foraging", tmp_path, specs=[HOM], robots="2,3", seeds=1, steps=20,
              executor=in_process, progress=False)
    with open(tmp_path / "results.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 2
    expected = {f"platform_{k}": v for k, v in platform_record().items() if k != "fsmlang"}
    for row in rows:
        assert {k: row[k] for k in expected} == expected and row["fsmlang"] == __version__
    header = list(rows[0])
    assert header[-len(expected):] == list(expected)  # after the metrics, the platform
