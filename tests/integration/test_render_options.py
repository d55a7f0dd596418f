"""`simulate --render`: a .png is one picture of the run's end; after a progress bar the GIF's
rendering is announced; any other suffix is refused."""

from __future__ import annotations

from fsmlang.cli import main
from fsmlang.sim import run_simulation

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def test_a_png_render_is_the_last_moment_alone(tmp_path, capsys):
    out = tmp_path / "end.png"
    assert main(["simulate", "foraging", "--robots", "2", "--steps", "20", "--render", str(out)]) == 0
    assert out.read_bytes().startswith(PNG_MAGIC)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["end.png"]


def test_other_suffixes_are_refused(tmp_path, capsys):
    assert main(["simulate", "foraging", "--steps", "20", "--render", str(tmp_path / "x.mp3")]) == 2
    assert "--render needs a .gif (the run) or .png (its last moment) file name" in \
        capsys.readouterr().err
    assert not list(tmp_path.iterdir())


def test_the_gif_render_is_announced_after_the_progress_bar(tmp_path, capsys):
    gif = tmp_path / "run.gif"
    run_simulation("foraging", robots=2, steps=20, render_path=gif, progress=True)
    err = capsys.readouterr().err
    assert err.rstrip().endswith(f"simulate foraging: rendering 21 frames to {gif} ...")
    assert err.index("100% 20/20 steps\n") < err.index("rendering")
    assert gif.read_bytes().startswith(b"GIF8")
