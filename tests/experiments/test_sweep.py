"""run_sweep with in-process executors: grid order whatever the completion order, resumption, plots."""

import csv
from pathlib import Path

import pytest

from fsmlang.diagnostics import UsageError
from fsmlang.experiments import run_sweep
from fsmlang.experiments.cluster import in_process
from fsmlang.experiments.runner import run_one

SPECS = Path(__file__).resolve().parents[2] / "specs"
HOM = str(SPECS / "hom_for.fsp")
TEAM = f"{SPECS / 'spec_for_red.fsp'}:1,{SPECS / 'spec_for_blue.fsp'}:1"
SMALL = {"robots": "2,4", "seeds": 2, "steps": 60}


class Recorder:
    """An executor that runs in reverse order (as a cluster might finish) and records what it ran."""

    def __init__(self, fail_after=None):
        self.ran = []
        self.fail_after = fail_after

    def __call__(self, runs):
        for i in reversed(range(len(runs))):
            if self.fail_after is not None and len(self.ran) == self.fail_after:
                raise KeyboardInterrupt
            self.ran.append((runs[i].robots, runs[i].seed))
            yield i, run_one(runs[i])


def rows_of(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def test_rows_follow_the_grid_and_a_rerun_changes_nothing(tmp_path):
    rec = Recorder()
    result = run_sweep("foraging", tmp_path, specs=[HOM], executor=rec, **SMALL)
    rows = rows_of(tmp_path / "results.csv")
    assert [(r["robots"], r["seed"]) for r in rows] == [("2", "0"), ("2", "1"), ("4", "0"),
                                                        ("4", "1")]
    assert rec.ran[0] == (4, 1)  # completion order was the reverse of the grid's
    assert {"robots", "seed", "delivered", "social_entropy", "delivered_red"} <= set(rows[0])
    assert result.ran == 4 and result.resumed == 0
    assert result.plot_path == tmp_path / "delivered_vs_robots.png"
    assert result.plot_path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    first = (tmp_path / "results.csv").read_bytes()
    again = Recorder()
    result = run_sweep("foraging", tmp_path, specs=[HOM], executor=again, **SMALL)
    assert again.ran == [] and result.ran == 0 and result.resumed == 4
    assert (tmp_path / "results.csv").read_bytes() == first


def test_the_csv_does_not_depend_on_completion_order(tmp_path):
    run_sweep("foraging", tmp_path / "a", specs=[HOM], executor=Recorder(), **SMALL)
    run_sweep("foraging", tmp_path / "b", specs=[HOM], executor=in_process, **SMALL)
    assert (tmp_path / "a/results.csv").read_bytes() == (tmp_path / "b/results.csv").read_bytes()


def test_an_interrupted_sweep_resumes_where_it_stopped(tmp_path):
    with pytest.raises(KeyboardInterrupt):
        run_sweep("foraging", tmp_path, specs=[HOM], executor=Recorder(fail_after=3), **SMALL)
    assert len(rows_of(tmp_path / "results.csv")) == 3  # each finished run was saved at once
    rest = Recorder()
    run_sweep("foraging", tmp_path, specs=[HOM], executor=rest, **SMALL)
    assert rest.ran == [(2, 0)]
    fresh = tmp_path / "fresh"
    run_sweep("foraging", fresh, specs=[HOM], executor=in_process, **SMALL)
    assert (tmp_path / "results.csv").read_bytes() == (fresh / "results.csv").read_bytes()
    assert not list(tmp_path.glob(".results.csv.*"))  # no temp file left behind


def test_a_larger_grid_runs_only_the_new_runs_and_keeps_older_rows(tmp_path):
    run_sweep("foraging", tmp_path, specs=[HOM], executor=in_process, robots="2", seeds=1,
              steps=60)
    rec = Recorder()
    result = run_sweep("foraging", tmp_path, specs=[HOM], teams=[TEAM], executor=rec,
                       robots="2", seeds=2, steps=60)
    assert sorted(rec.ran) == [(2, 0), (2, 1), (2, 1)]
    rows = rows_of(tmp_path / "results.csv")
    assert [(Path(r["specs"].split(":")[0]).name, r["seed"]) for r in rows] == [
        ("hom_for.fsp", "0"), ("hom_for.fsp", "1"), ("spec_for_red.fsp", "0"),
        ("spec_for_red.fsp", "1")]
    assert [r["caste_entropy"] for r in rows] == ["0", "0", "1", "1"]
    assert len(result.rows) == 4
    # a sweep over fewer runs keeps the others after its own
    run_sweep("foraging", tmp_path, teams=[TEAM], executor=in_process, robots="2", seeds=1,
              steps=60)
    rows = rows_of(tmp_path / "results.csv")
    assert len(rows) == 4 and rows[0]["specs"] == result.rows[2]["specs"]


def test_parameters_are_columns_and_part_of_the_key(tmp_path):
    result = run_sweep("foraging", tmp_path, specs=[HOM], executor=in_process, robots="2",
                       seeds=1, steps=40, params=["v_max=0.4,0.5"])
    rows = rows_of(result.results_path)
    assert [r["v_max"] for r in rows] == ["0.4", "0.5"]
    assert list(rows[0])[:12] == ["task", "specs", "robots", "seed", "steps", "spec_sha256",
                                  "fsmlang", "radius", "v_max", "a_max", "eta", "rho_0"]
    assert "v_max=0.4" in result.summary
    assert rows[0]["delivered"] != "" and rows[0]["rho_0"] == "0.5"
    # the default run is the swept run at the default value (0.5), not the one at 0.4
    rec = Recorder()
    again = run_sweep("foraging", tmp_path, specs=[HOM], executor=rec, robots="2", seeds=1,
                      steps=40)
    assert rec.ran == [] and again.rows == rows[1:]
    rec = Recorder()
    run_sweep("foraging", tmp_path, specs=[HOM], executor=rec, robots="2", seeds=1, steps=40,
              params=["v_max=0.3"])
    assert rec.ran == [(2, 0)]


@pytest.mark.parametrize("kwargs, message", [
    ({"task": "fooraging"}, "did you mean 'foraging'"),
    ({"robots": "2,a"}, "'a' is not an integer"),
    ({"seeds": 0}, "--seeds must be an integer >= 1"),
    ({"steps": "many"}, "--steps must be an integer"),
    ({"specs": [str(SPECS / "formation.fsp")]}, "does not match the foraging task"),
    ({"specs": [HOM, HOM]}, "given twice"),
    ({"metric": "deliverd"}, "not a foraging metric"),
    ({"task": "soccer", "robots": "4"}, "robots must be 10"),
    ({"params": ["v_max=0.5"], "task": "soccer"}, "no parameter"),
])
def test_bad_input_fails_before_any_run(tmp_path, kwargs, message):
    rec = Recorder()
    args = {"task": "foraging", "robots": "2", "seeds": 1, "steps": 5, **kwargs}
    with pytest.raises(UsageError, match=message):
        run_sweep(args.pop("task"), tmp_path / "out", executor=rec, **args)
    assert rec.ran == [] and not (tmp_path / "out").exists()


def test_results_that_are_not_a_sweep_are_refused(tmp_path):
    (tmp_path / "results.csv").write_text("a,b\n1,2\n")
    with pytest.raises(UsageError, match="not a sweep results file"):
        run_sweep("foraging", tmp_path, executor=in_process, robots="2", steps=5)
    (tmp_path / "f").write_text("")
    with pytest.raises(UsageError, match="is a file"):
        run_sweep("foraging", tmp_path / "f", executor=in_process, robots="2", steps=5)
