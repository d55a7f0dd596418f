"""`fsmlang simulate`: the specs in specs/, files written, exit codes on bad input."""

import json
from pathlib import Path

import pytest

import fsmlang
from fsmlang.cli import main

SPECS = Path(__file__).resolve().parents[2] / "specs"
needs_compiler = pytest.mark.skipif(not hasattr(fsmlang, "compile_lts"),
                                    reason="fsmlang.compile_lts is not available")


@needs_compiler
def test_hom_for_spec_drives_foraging(tmp_path, capsys):
    code = main(["simulate", "foraging", "--spec", str(SPECS / "hom_for.fsp"), "--robots", "4",
                 "--steps", "600", "--seed", "3", "--out", str(tmp_path)])
    assert code == 0
    m = json.loads((tmp_path / "metrics.json").read_text())
    assert set(m.pop("platform")) >= {"cpu", "numpy", "numpy_simd"}  # the file says where it ran
    assert m == json.loads(capsys.readouterr().out)
    assert m["steps"] == 600 and m["seed"] == 3 and m["nan_events"] == 0
    assert set(m["state_visits"]) == {"OFF", "WANDER", "ACQUIRE_RED", "DELIVER_RED",
                                      "ACQUIRE_BLUE", "DELIVER_BLUE"}
    assert (tmp_path / "trace.jsonl").read_text().count("\n") >= 4


@needs_compiler
def test_soccer_and_formation_specs(tmp_path):
    assert main(["simulate", "soccer", "--spec", str(SPECS / "soccer_forward.fsp"), "--spec",
                 str(SPECS / "soccer_goalkeeper.fsp"), "--steps", "50", "--out",
                 str(tmp_path / "s")]) == 0
    assert set(json.loads((tmp_path / "s" / "metrics.json").read_text())) >= {"goals", "kicks"}
    assert main(["simulate", "formation", "--spec", str(SPECS / "formation.fsp"), "--steps", "50",
                 "--shape", "diamond", "--out", str(tmp_path / "f")]) == 0
    m = json.loads((tmp_path / "f" / "metrics.json").read_text())
    assert {"mean_position_error", "spacing", "percent_out_of_formation"} <= set(m)


@needs_compiler
def test_spec_for_another_task_exits_2(capsys):
    assert main(["simulate", "foraging", "--spec", str(SPECS / "formation.fsp"), "--steps", "5"]) == 2
    err = capsys.readouterr().err
    assert "does not match the foraging task" in err and "FORM_UP" in err


@pytest.mark.parametrize("argv, message", [
    (["simulate", "juggling"], "unknown task 'juggling'"),
    (["simulate", "foraging", "--robots", "0"], "robots must be an integer >= 1"),
    (["simulate", "foraging", "--steps", "-1"], "steps must be an integer >= 1"),
    (["simulate", "soccer", "--robots", "4"], "two teams of five"),
])
def test_bad_input_exits_2(argv, message, capsys):
    assert main(argv) == 2
    assert message in capsys.readouterr().err


def test_render_writes_gif_and_pictures(tmp_path):
    from PIL import Image

    gif = tmp_path / "run.gif"
    assert main(["simulate", "formation", "--steps", "30", "--render", str(gif)]) == 0
    with Image.open(gif) as im:
        assert im.format == "GIF" and im.n_frames > 1
    assert (tmp_path / "run_metrics.png").stat().st_size > 0
    assert (tmp_path / "run_field.png").stat().st_size > 0


def test_animation_frames_follow_fps_and_duration_and_png_is_a_snapshot(tmp_path, capsys):
    from PIL import Image

    gif = tmp_path / "run.gif"
    assert main(["simulate", "soccer", "--steps", "200", "--render", str(gif), "--fps", "5",
                 "--duration", "2", "--progress"]) == 0
    assert "rendering 10 frames" in capsys.readouterr().err
    with Image.open(gif) as im:
        assert im.n_frames == 10 and im.size[0] > 480 and im.info["duration"] == 200
    png = tmp_path / "last.png"
    assert main(["simulate", "formation", "--steps", "20", "--render", str(png)]) == 0
    with Image.open(png) as im:
        assert im.format == "PNG" and im.size[0] > 480
    assert sorted(p.name for p in tmp_path.iterdir()) == ["last.png", "run.gif", "run_field.png",
                                                          "run_metrics.png"]


def test_mp4_is_written_through_ffmpeg_or_refused_with_what_to_do(tmp_path, capsys):
    from matplotlib.animation import writers

    mp4 = tmp_path / "run.mp4"
    code = main(["simulate", "formation", "--steps", "20", "--render", str(mp4), "--duration", "1"])
    if writers.is_available("ffmpeg"):
        assert code == 0 and mp4.stat().st_size > 0
    else:
        assert code == 2 and "use --render FILE.gif" in capsys.readouterr().err
        assert not list(tmp_path.iterdir())  # refused before any run or file


def test_metrics_carry_no_float_noise(capsys):
    assert main(["simulate", "formation", "--steps", "300"]) == 0
    out = capsys.readouterr().out
    assert not [t for t in out.replace(",", " ").split() if "." in t and len(t.split(".")[1]) > 10]


@pytest.mark.parametrize("shape", ["line", "column", "diamond", "wedge"])
def test_every_shape_passes_near_an_obstacle_on_its_way(shape, capsys):
    assert main(["simulate", "formation", "--shape", shape, "--steps", "700"]) == 0
    m = json.loads(capsys.readouterr().out)
    from fsmlang.sim.tasks.formation import AVOID_SPHERE

    assert m["closest_obstacle_m"] is not None and m["closest_obstacle_m"] < AVOID_SPHERE
    assert m["travel_s"] > 0 and m["nan_events"] == 0
