"""``fwmav animate``: videos whose frames show the wings beating and the body moving, written
whole or not at all."""
import numpy as np
import pytest

from fwmav.analysis import animation
from fwmav.analysis.animation import animate, frame_times
from fwmav.cli import main
from fwmav.errors import ConfigError
from fwmav.output import load

imageio_ffmpeg = pytest.importorskip("imageio_ffmpeg")


def read_mp4(path):
    reader = imageio_ffmpeg.read_frames(str(path))
    meta = next(reader)
    width, height = meta["size"]
    return [np.frombuffer(f, np.uint8).reshape(height, width, 3) for f in reader]


def test_frames_are_taken_at_the_speed_asked_for(flapping_run):
    result = load(flapping_run)
    times = frame_times(result, speed=0.05, fps=30.0)
    np.testing.assert_allclose(np.diff(times), 0.05 / 30.0)
    assert times[0] == 0.0 and times[-1] <= result.t[-1] + 1e-12
    with pytest.raises(ConfigError, match="start < end"):
        frame_times(result, 0.05, 30.0, start=0.05, end=0.01)


def test_an_mp4_of_flapping_wings_shows_them_at_different_strokes(flapping_run, tmp_path):
    out = tmp_path / "flight.mp4"
    assert main(["animate", str(flapping_run), "--out", str(out), "--end", str(1 / 34)]) == 0
    frames = read_mp4(out)
    assert len(frames) == len(frame_times(load(flapping_run), 0.05, 30.0, end=1 / 34))
    # a wingbeat at 0.05 x lasts 0.59 s of video, 17 frames: the strokes differ within it
    first, quarter = frames[0].astype(int), frames[4].astype(int)
    assert np.mean(np.any(np.abs(first - quarter) > 40, axis=2)) > 0.005
    assert list(tmp_path.iterdir()) == [out]              # no temporary file left


def test_a_gif_is_written_with_pillow(flapping_run, tmp_path):
    from PIL import Image
    out = tmp_path / "flight.gif"
    n = animate(load(flapping_run), out, end=0.01)
    with Image.open(out) as image:
        assert image.n_frames == n and image.size == animation.GIF_SIZE


def test_a_run_recorded_once_a_wingbeat_is_warned_of(flapping_run, tmp_path):
    import dataclasses
    result = load(flapping_run)
    coarse = dataclasses.replace(result, t=result.t[::50],
                                 signals={k: v[::50] for k, v in result.signals.items()})
    lines = []
    animate(coarse, tmp_path / "a.gif", speed=0.5, fps=10, warn=lines.append)
    assert "recorded 1 times a wingbeat" in lines[0]
    assert "--param scenario.output_step=" in lines[0]


def test_an_interrupted_animation_leaves_no_file(flapping_run, tmp_path, monkeypatch):
    calls = []
    original = animation.Scene.draw

    def draw(self, *args, **kwargs):
        calls.append(1)
        if len(calls) == 3:
            raise KeyboardInterrupt
        return original(self, *args, **kwargs)
    monkeypatch.setattr(animation.Scene, "draw", draw)
    assert main(["animate", str(flapping_run), "--out", str(tmp_path / "f.mp4")]) == 130
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("args, message", [
    (["--out", "flight.avi"], "give a .mp4 or a .gif"),
    (["--speed", "0"], "must be positive"),
    (["--start", "1.0"], "start < end"),
])
def test_bad_animation_options_are_one_line_and_exit_2(flapping_run, tmp_path, capsys,
                                                       monkeypatch, args, message):
    monkeypatch.chdir(tmp_path)
    try:
        code = main(["animate", str(flapping_run), *args])
    except SystemExit as exc:          # argparse's own refusal
        code = exc.code
    assert code == 2
    assert message in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_a_directory_without_a_run_is_refused(tmp_path, capsys):
    assert main(["animate", str(tmp_path)]) == 2
    assert "no run.json here" in capsys.readouterr().err
