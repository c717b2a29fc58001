"""``fwmav animate``: a recorded run as a video of its 3-D view (:mod:`.scene`).

Frames are taken at a steady rate of simulated time, ``speed / fps`` seconds apart, and the
recorded signals are interpolated linearly between their samples. A flapping run shows its
wings only as finely as it was recorded: a run recorded once a wingbeat (the shipped
flapping scenarios' default output step) shows the wings at one phase of the stroke, so
:func:`animate` warns when a run holds fewer than :data:`MIN_SAMPLES_PER_WINGBEAT` samples a
wingbeat and suggests the output step that gives 50.

MP4 is encoded by imageio-ffmpeg (its wheel carries ffmpeg; the ``video`` extra), H.264 in
yuv420p, which every player reads; GIF by Pillow, at a smaller size and at most
:data:`MAX_GIF_FRAMES` frames, since a GIF holds every frame whole. Either file is written
aside and moved into place once complete.
"""
from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np

from fwmav.analysis.scene import Scene, geometry
from fwmav.engine.result import ATTITUDE_AXES, POSITION_AXES, SimulationResult, atomic_output
from fwmav.errors import ConfigError

MIN_SAMPLES_PER_WINGBEAT = 8
MAX_GIF_FRAMES = 1500
MP4_SIZE = (800, 600)
GIF_SIZE = (480, 360)
#: The most points a drawn path has (a longer record is thinned for drawing).
PATH_POINTS = 600
WINGS = ("stroke_left", "stroke_right", "rotation_left", "rotation_right")


def video_format(path) -> str:
    """``"mp4"`` or ``"gif"`` from the file's suffix; a ConfigError for any other, or for
    MP4 without imageio-ffmpeg."""
    suffix = Path(path).suffix.lower()
    if suffix not in (".mp4", ".gif"):
        raise ConfigError(f"{path}: give a .mp4 or a .gif file to write")
    if suffix == ".mp4":
        try:
            import imageio_ffmpeg  # noqa: F401
        except ImportError:
            raise ConfigError("an MP4 needs imageio-ffmpeg: pip install 'fwmav[video]' "
                              "(or write a .gif)") from None
    return suffix[1:]


def vehicle_geometry(result: SimulationResult) -> dict:
    """The view's geometry of a run's vehicle: what ``run.json`` recorded, else the shipped
    vehicle of that name, else a body of 2 cm without wings."""
    recorded = result.metadata.get("geometry")
    if isinstance(recorded, dict) and "body" in recorded:
        return recorded
    from fwmav.vehicle.model import load_vehicle, shipped_vehicles
    if result.vehicle in shipped_vehicles():
        return geometry(load_vehicle(result.vehicle))
    return {"body": [0.02, 0.012, 0.025], "wing": None, "wingbeat_frequency": None}


def default_speed(result: SimulationResult, shape: dict) -> float:
    """Simulated seconds per second of video: 0.05 where wings beat and were recorded finely
    enough to be seen (a 34 Hz wingbeat in 0.6 s), else 1."""
    return 0.05 if "stroke_left" in result.names and _per_wingbeat(result, shape) >= \
        MIN_SAMPLES_PER_WINGBEAT else 1.0


def _per_wingbeat(result, shape):
    frequency = shape.get("wingbeat_frequency")
    if not frequency or result.t.size < 2:
        return math.inf
    return 1.0 / (float(np.median(np.diff(result.t))) * frequency)


def frame_times(result: SimulationResult, speed: float, fps: float, start=None, end=None):
    """The simulated instants of the frames, from ``start`` to ``end`` (default: the
    recorded run up to where it stopped)."""
    t = result.t
    finite = t[np.isfinite(result["roll"]) & np.isfinite(result["x"])]
    if finite.size == 0:
        raise ConfigError(f"{result.label}: no recorded pose to animate")
    first = float(finite[0]) if start is None else float(start)
    last = float(finite[-1]) if end is None else float(end)
    if not (finite[0] <= first < last <= finite[-1] + 1e-12) and not (
            finite.size == 1 and first == last):
        raise ConfigError(f"--start/--end: give {finite[0]:g} <= start < end <= "
                          f"{finite[-1]:g} s (the recorded run)")
    step = speed / fps
    return first + step * np.arange(int(math.floor((last - first) / step + 1e-9)) + 1)


def animate(result: SimulationResult, path, *, speed=None, fps=30.0, start=None, end=None,
            warn=print, progress=None) -> int:
    """Write the video of a run to ``path`` (.mp4 or .gif); return its number of frames.

    Parameters
    ----------
    result : SimulationResult
        A recorded run (:func:`fwmav.load`).
    path : str or os.PathLike
        The file to write, replaced only once complete.
    speed : float, optional
        Simulated seconds per second of video (:func:`default_speed`).
    fps : float
        Frames per second of the video.
    start, end : float, optional
        The span of simulated time to show, s.
    warn : callable
        Called with a line of text when the wings were recorded too coarsely to be seen.
    progress : callable, optional
        Called with the number of frames drawn so far, and the total.
    """
    kind = video_format(path)
    shape = vehicle_geometry(result)
    per_beat = _per_wingbeat(result, shape)
    if "stroke_left" in result.names and per_beat < MIN_SAMPLES_PER_WINGBEAT:
        step = 1.0 / (50 * shape["wingbeat_frequency"])
        warn(f"fwmav: warning: {result.label} is recorded {per_beat:.3g} times a wingbeat: "
             f"its wings are drawn where they were recorded, not beating; run it with "
             f"--param scenario.output_step={step!r} (50 a wingbeat) to see them beat")
    speed = default_speed(result, shape) if speed is None else float(speed)
    times = frame_times(result, speed, fps, start, end)
    if kind == "gif" and times.size > MAX_GIF_FRAMES:
        raise ConfigError(f"{times.size} frames are too many for a GIF (at most "
                          f"{MAX_GIF_FRAMES}): write an .mp4, or show less with --end or a "
                          f"larger --speed")
    signals = _sampled(result, times)
    ok = np.isfinite(result["x"]) & np.isfinite(result["y"]) & np.isfinite(result["z"])
    every = max(1, int(ok.sum()) // PATH_POINTS)        # a path of a few hundred points
    flown_all = np.column_stack([result[a] for a in POSITION_AXES])[ok][::every]
    flown_t = result.t[ok][::every]
    reference = np.column_stack([result[f"{a}_ref"] for a in POSITION_AXES])
    reference = reference[np.all(np.isfinite(reference), axis=1)][::every]
    everything = np.vstack((flown_all, reference)) if reference.size else flown_all
    scene = Scene(shape, everything.min(axis=0), everything.max(axis=0),
                  MP4_SIZE if kind == "mp4" else GIF_SIZE)
    label = f"{result.label} on {result.vehicle}"

    def frames():
        for k, t in enumerate(times):
            s = {name: values[k] for name, values in signals.items()}
            e_r = math.sqrt(sum(s[f"e_{a}"] ** 2 for a in ATTITUDE_AXES))
            e_t = math.sqrt(sum(s[f"e_{a}"] ** 2 for a in POSITION_AXES))
            text = (f"{label}\nt = {t:8.4f} s   (x{speed:g})\n"
                    f"|e_r1| = {1e3 * e_r:8.3f} mrad\n|e_t1| = {1e3 * e_t:8.3f} mm")
            wings = [s[w] for w in WINGS] if "stroke_left" in s else None
            yield scene.draw([s[a] for a in ATTITUDE_AXES], [s[a] for a in POSITION_AXES],
                             wings=wings,
                             flown=np.vstack((flown_all[flown_t <= t],
                                              [[s[a] for a in POSITION_AXES]])),
                             reference=reference, text=text)
            if progress is not None:
                progress(k + 1, times.size)

    Path(path).parent.mkdir(parents=True, exist_ok=True)
    with atomic_output(path) as tmp:
        if kind == "mp4":
            _write_mp4(frames(), tmp, scene.size, fps)
        else:
            _write_gif(frames(), tmp, fps)
    return int(times.size)


def _sampled(result, times):
    names = [*ATTITUDE_AXES, *POSITION_AXES, *(f"e_{a}" for a in ATTITUDE_AXES + POSITION_AXES)]
    names += [w for w in WINGS if w in result.names]
    out = {}
    for name in names:
        values = result[name]
        keep = np.isfinite(values)
        out[name] = np.interp(times, result.t[keep], values[keep])
    return out


def _write_mp4(frames, path: Path, size, fps) -> None:
    import imageio_ffmpeg
    writer = imageio_ffmpeg.write_frames(os.fspath(path), size, fps=fps, codec="libx264",
                                         pix_fmt_out="yuv420p", macro_block_size=8,
                                         output_params=["-f", "mp4"], quality=7)
    writer.send(None)
    try:
        for frame in frames:
            writer.send(np.ascontiguousarray(frame))
    finally:
        writer.close()


def _write_gif(frames, path: Path, fps) -> None:
    from PIL import Image
    images = [Image.fromarray(frame).quantize(colors=128, method=Image.Quantize.MEDIANCUT)
              for frame in frames]
    images[0].save(path, format="GIF", save_all=True, append_images=images[1:],
                   duration=max(20, int(round(1000.0 / fps))), loop=0, optimize=False)
