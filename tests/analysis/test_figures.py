"""Tests of the paper's figures: file names, valid PNGs, readable ranges, labels, early stops."""

import dataclasses
import struct
import subprocess
import sys
import time

import matplotlib
import numpy as np
import pytest

import fwmav.analysis.figures as figures
from fwmav.analysis.metrics import default_window
from fwmav.analysis.figures import (
    FIGURE_KINDS,
    PAPER_FIGURES,
    comparison_figure,
    figure_caption,
    figure_filename,
    scenario_figures,
)
from fwmav.engine.result import ATTITUDE_AXES, POSITION_AXES, SIGNAL_NAMES, SimulationResult

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def synthetic_result(controller, duration=20.0, samples=20001, stopped_at=None):
    """Decaying sinusoids; the PD loop has no observer (NaN estimates)."""
    t = np.linspace(0.0, duration, samples)
    signals = {}
    for i, name in enumerate(SIGNAL_NAMES):
        scale = 1e-3 if name.startswith("e_") else 1.0
        signals[name] = scale * np.exp(-0.5 * t) * np.sin(np.pi * t + i)
    if controller == "pd":
        for axis in ATTITUDE_AXES:
            signals[f"d_hat_{axis}"] = np.full_like(t, np.nan)
    fields = {}
    if stopped_at is not None:
        keep = t <= stopped_at
        t = t[keep]
        signals = {name: values[keep] * np.exp(8 * t) for name, values in signals.items()}
        signals["pitch"][-1] = np.inf
        fields = dict(status=1, message=f"diverged at t = {stopped_at} s: |pitch| reached 85 deg")
    return SimulationResult(scenario=f"paper-{controller}", vehicle="unit",
                            attitude_controller=controller, t=t, signals=signals, **fields)


def png_size(path):
    """Width and height of a PNG file, checking its signature and IHDR chunk."""
    data = path.read_bytes()
    assert data[:8] == PNG_SIGNATURE
    assert data[12:16] == b"IHDR"
    assert data[-8:-4] == b"IEND"
    return struct.unpack(">II", data[16:24])


def expected_names():
    return [
        f"fig{first + k:02d}_{controller.replace('-', '_')}_{kind}.png"
        for controller, first in PAPER_FIGURES.items()
        for k, kind in enumerate(FIGURE_KINDS)
    ]


def test_paper_figure_table():
    assert dict(PAPER_FIGURES) == {
        "pd": 4, "model-based": 10, "nn-full-state": 16, "nn-output-feedback": 22,
    }
    assert FIGURE_KINDS == ("attitude_tracking", "position_tracking", "attitude_errors",
                            "position_errors", "attitude_inputs", "position_inputs")
    names = expected_names()
    assert names[0] == "fig04_pd_attitude_tracking.png"
    assert names[-1] == "fig27_nn_output_feedback_position_inputs.png"
    assert [figure_filename(c, k) for c in PAPER_FIGURES for k in FIGURE_KINDS] == names


def test_captions_follow_the_paper():
    assert figure_caption("pd", "attitude_tracking") == (
        "Fig. 4. Tracking performances of the attitude q_r by the PD control.")
    assert figure_caption("model-based", "attitude_inputs") == (
        "Fig. 14. Control inputs u_r0 of the attitude control by the model-based control.")
    assert figure_caption("nn-output-feedback", "position_errors") == (
        "Fig. 25. Tracking errors e_t1 of the position by the NN control with output feedback.")


@pytest.fixture(scope="module")
def all_figures(tmp_path_factory):
    """All 25 figures, written once; prints the time taken."""
    outdir = tmp_path_factory.mktemp("figures") / "new" / "dir"  # created on demand
    results = [synthetic_result(c, stopped_at=0.83 if c == "pd" else None)
               for c in PAPER_FIGURES]
    start = time.perf_counter()
    paths = [path for result in results for path in scenario_figures(result, outdir)]
    paths.append(comparison_figure(results, outdir))
    elapsed = time.perf_counter() - start
    print(f"\n25 figures written in {elapsed:.2f} s")
    return outdir, paths


def test_the_24_paper_figures_and_the_comparison_are_written(all_figures):
    outdir, paths = all_figures
    assert [p.name for p in paths] == expected_names() + ["comparison.png"]
    assert sorted(p.name for p in outdir.iterdir()) == sorted(p.name for p in paths)


def test_files_are_valid_pngs_of_sensible_size(all_figures):
    _, paths = all_figures
    for path in paths:
        width, height = png_size(path)
        assert 400 <= width <= 2000 and 400 <= height <= 2000
        assert 10_000 < path.stat().st_size < 2_000_000


def test_failed_run_still_draws_with_its_message(tmp_path, monkeypatch):
    result = synthetic_result("nn-full-state", stopped_at=0.5)
    pages = []
    original_save = figures.save_figure

    def capture(figure, path):
        pages.append([text.get_text() for text in figure.texts])
        return original_save(figure, path)

    monkeypatch.setattr(figures, "save_figure", capture)
    paths = scenario_figures(result, tmp_path)
    assert len(paths) == len(pages) == 6
    for path, texts in zip(paths, pages):
        png_size(path)
        assert any(result.message in text for text in texts)


def test_comparison_of_a_single_run(tmp_path):
    path = comparison_figure([synthetic_result("model-based")], tmp_path)
    assert path == tmp_path / "comparison.png"
    png_size(path)


def test_degenerate_runs_still_draw(tmp_path):
    zero = SimulationResult("zero", "unit", "pd", np.linspace(0.0, 1.0, 11),
                            {name: np.zeros(11) for name in SIGNAL_NAMES})
    empty = SimulationResult("empty", "unit", "model-based", np.array([]),
                             {name: np.array([]) for name in SIGNAL_NAMES},
                             status=3, message="failed before the first step")
    for result in (zero, empty):
        for path in scenario_figures(result, tmp_path / result.scenario):
            png_size(path)
    png_size(comparison_figure([zero, empty], tmp_path))  # nothing positive on a log axis
    png_size(comparison_figure([], tmp_path / "none"))


def test_a_user_controller_gets_the_six_figures_unnumbered(tmp_path):
    result = synthetic_result("pd", samples=201)
    result = SimulationResult("s", "v", "my-lqr", result.t, result.signals)
    paths = scenario_figures(result, tmp_path)
    assert [p.name for p in paths] == [f"my_lqr_{kind}.png" for kind in FIGURE_KINDS]
    assert figure_caption("my-lqr", "attitude_errors") == (
        "Figure. Tracking errors e_r1 of the attitude by the my-lqr control.")
    with pytest.raises(ValueError, match="unknown figure kind"):
        figure_filename("my-lqr", "bode")


def test_pyplot_is_not_imported():
    code = (
        "import sys, numpy as np\n"
        "from fwmav.analysis.figures import scenario_figures\n"
        "print('matplotlib.pyplot' in sys.modules)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "False"


def test_global_backend_is_untouched(tmp_path):
    before = matplotlib.get_backend()
    scenario_figures(synthetic_result("pd", samples=201), tmp_path)
    assert matplotlib.get_backend() == before


# --- What the figures show ------------------------------------------------------------

#: The signals drawn on each error and input figure.
SIGNAL_KINDS = {
    f"{loop}_{what}": [f"{prefix}_{axis}" for axis in axes]
    for loop, axes in (("attitude", ATTITUDE_AXES), ("position", POSITION_AXES))
    for what, prefix in (("errors", "e"), ("inputs", "u"))
}


def paper_like_result(stop=None):
    """Like the paper's runs: e(0) = 0.01 settles within 0.1 s to errors 1e8 times smaller,
    u(0) = -1840 N m to +-10 N m. ``stop``: the run diverges there (NaN after, as the
    engine reports it)."""
    t = np.linspace(0.0, 20.0, 2001)
    decay = np.exp(-t / 0.02)
    signals = {}
    for i, name in enumerate(SIGNAL_NAMES):
        wave = np.sin(2 * np.pi * t / 6.3 + i)
        if name.startswith("e_"):
            signals[name] = 0.01 * decay + 1e-10 * wave
        elif name.startswith("u_"):
            signals[name] = -1840.0 * decay + 10.0 * wave
        else:
            signals[name] = 0.2 * wave
    fields = {}
    if stop is not None:
        signals = {name: np.where(t <= stop, values * np.exp(10 * t), np.nan)
                   for name, values in signals.items()}
        fields = dict(status=1, t_stop=stop,
                      message=f"diverged at t = {stop} s: a plant state exceeded the limit")
    return SimulationResult("paper-model-based", "hummingbird-robot", "model-based", t,
                            signals, **fields)


def drawn_pages(result, tmp_path, monkeypatch, draw=scenario_figures):
    """What each written figure shows: per file name, per axes its limits, lines and texts."""
    pages = {}
    original_save = figures.save_figure

    def capture(figure, path):
        pages[path.name] = {
            "panels": [dict(xlim=axes.get_xlim(), ylim=axes.get_ylim(),
                            lines=[tuple(np.array(v, dtype=float) for v in line.get_data())
                                   for line in axes.lines],
                            colors=[line.get_color() for line in axes.lines],
                            styles=[line.get_linestyle() for line in axes.lines])
                       for axes in figure.axes],
            "texts": [text.get_text() for text in figure.texts]
                     + [text.get_text() for axes in figure.axes for text in axes.texts],
            "legend": [text.get_text() for legend in
                       [*figure.legends, *(axes.get_legend() for axes in figure.axes)]
                       if legend is not None for text in legend.get_texts()],
        }
        return original_save(figure, path)

    monkeypatch.setattr(figures, "save_figure", capture)
    draw(result, tmp_path)
    return pages


def panels_showing(page, t, values):
    """The panels with a line through exactly these samples (within their time span)."""
    found = []
    for panel in page["panels"]:
        for x, y in panel["lines"]:
            inside = (x >= t[0]) & (x <= t[-1])
            if inside.sum() == t.size and np.allclose(y[inside], values, rtol=1e-9, atol=0):
                found.append(panel)
    return found


def readable(panel, values):
    """The y-range holds the values, and they span more than 30 % of it."""
    low, high = panel["ylim"]
    return (low <= values.min() and values.max() <= high
            and values.max() - values.min() > 0.3 * (high - low))


def check_signal_figures(result, pages):
    t_start, t_end = default_window(result.t[-1])
    window = (result.t >= t_start) & (result.t <= t_end)
    for kind, signals in SIGNAL_KINDS.items():
        page = pages[figure_filename(result.attitude_controller, kind)]
        for name in signals:
            values = result[name]
            steady = panels_showing(page, result.t[window], values[window])
            assert any(readable(panel, values[window]) for panel in steady), (
                f"{kind}: {name} over [{t_start}, {t_end}] s is not readable on "
                f"{[panel['ylim'] for panel in steady]}")
            # The transient: the first sample inside a panel, not on its y-axis.
            start = [panel for panel in panels_showing(page, result.t[:1], values[:1])
                     if panel["xlim"][0] < result.t[0] < panel["xlim"][1]
                     and panel["ylim"][0] < values[0] < panel["ylim"][1]]
            assert start, f"{kind}: {name}(0) = {values[0]:g} is not visible"


def test_error_and_input_figures_show_the_metrics_window_and_the_transient(
        tmp_path, monkeypatch):
    result = paper_like_result()
    check_signal_figures(result, drawn_pages(result, tmp_path, monkeypatch))


def test_a_short_real_run_shows_its_window_and_transient(tmp_path, monkeypatch):
    from fwmav.simulation import simulate
    result = simulate("paper-model-based", duration=2.0)
    assert result.succeeded
    check_signal_figures(result, drawn_pages(result, tmp_path, monkeypatch))


def test_a_run_that_stopped_before_the_window_is_drawn_up_to_its_stop(tmp_path, monkeypatch):
    result = paper_like_result(stop=0.64)
    pages = drawn_pages(result, tmp_path, monkeypatch)
    assert len(pages) == 6
    before = result.t <= 0.64
    for kind, signals in SIGNAL_KINDS.items():
        page = pages[figure_filename("model-based", kind)]
        assert any(result.message in text for text in page["texts"])
        assert any("stopped at t = 0.64 s" in text for text in page["texts"])
        for name in signals:
            values = result[name][before]
            shown = panels_showing(page, result.t[before], values)
            assert any(readable(panel, values) for panel in shown), f"{kind}: {name}"


def test_runs_of_one_scenario_with_other_parameters_get_their_own_label_and_colour(
        tmp_path, monkeypatch):
    first = paper_like_result()
    runs = [dataclasses.replace(first, label=f"paper-model-based [attitude.K1={k}]")
            for k in (2, 4)]
    pages = drawn_pages(runs, tmp_path, monkeypatch, draw=comparison_figure)
    page = pages["comparison.png"]
    entries = page["legend"]
    assert len(entries) == 2 and len(set(entries)) == 2
    for run, entry in zip(runs, entries):
        assert run.label in entry
    for panel in page["panels"]:
        assert len(set(panel["colors"])) == 2
        assert len(set(panel["styles"])) == 2


def test_the_four_paper_controllers_keep_their_colours():
    runs = [synthetic_result(c, samples=11) for c in PAPER_FIGURES]
    colors = [color for color, _ in figures.run_styles(runs)]
    assert colors == ["tab:red", "tab:blue", "tab:green", "tab:purple"]
