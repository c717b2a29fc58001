"""Tests of the sweep figures: every scenario's distribution stays visible, failures draw."""

import numpy as np
import pandas as pd
import pytest

import fwmav.analysis.sweep_figures as sweep_figures
from fwmav.analysis.sweep_figures import error_distributions, failure_counts, metric_figure

LOOPS = ("attitude", "position")


def sweep_table(errors, failed=None):
    """A sweep table: ``errors`` maps each scenario to its attitude RMS errors (the position
    errors are 1e-4 of them); ``failed`` maps a scenario to its count of failed runs."""
    rows = []
    for scenario, values in errors.items():
        for value in values:
            rows.append(dict(run_id=len(rows), scenario=scenario, status=0, gain=value,
                             attitude_rms_error=value, position_rms_error=1e-4 * value))
        for _ in range((failed or {}).get(scenario, 0)):
            rows.append(dict(run_id=len(rows), scenario=scenario, status=1, gain=1.0,
                             attitude_rms_error=np.nan, position_rms_error=np.nan))
    return pd.DataFrame(rows)


@pytest.fixture
def saved(monkeypatch):
    """The figures given to ``_save``, by file name."""
    figures = {}
    original_save = sweep_figures._save

    def capture(figure, path):
        figures[path.name] = figure
        return original_save(figure, path)

    monkeypatch.setattr(sweep_figures, "_save", capture)
    return figures


def distribution_artists(figure, scenario):
    """The drawn shapes (histogram patches, lines) labelled with ``scenario``."""
    return [artist for axes in figure.axes for artist in (*axes.patches, *axes.lines)
            if str(artist.get_label()).startswith(scenario)]


def outline(artist):
    """Where an artist is drawn (its axes and its vertices in data coordinates) and how."""
    if hasattr(artist, "get_path") and not hasattr(artist, "get_xydata"):
        vertices = artist.get_patch_transform().transform(artist.get_path().vertices)
    else:
        vertices = artist.get_xydata()
    return artist.axes, np.round(np.asarray(vertices, dtype=float), 12), artist.get_linestyle()


def hides(upper, lower):
    """True if ``upper`` is drawn exactly over ``lower``: same axes, same shape, same style."""
    (axes_u, xy_u, style_u), (axes_l, xy_l, style_l) = outline(upper), outline(lower)
    return (axes_u is axes_l and xy_u.shape == xy_l.shape and np.array_equal(xy_u, xy_l)
            and style_u == style_l)


def test_two_scenarios_with_identical_errors_are_both_visible(tmp_path, saved):
    values = 10.0 ** np.linspace(-5, -3, 40)
    error_distributions(sweep_table({"sweep-a": values, "sweep-b": values}), tmp_path)
    figure = saved["errors.png"]
    shapes = {name: distribution_artists(figure, name) for name in ("sweep-a", "sweep-b")}
    for name, artists in shapes.items():
        # Each scenario has a drawn distribution of each loop.
        assert len({artist.axes for artist in artists}) >= len(LOOPS), name
    for a in shapes["sweep-a"]:
        for b in shapes["sweep-b"]:
            assert not hides(a, b) and not hides(b, a), "one distribution drawn under another"


def test_each_panel_counts_its_runs_and_failures(tmp_path, saved):
    table = sweep_table({"sweep-a": [1e-4, 2e-4], "sweep-b": [1e-3]}, failed={"sweep-b": 2})
    error_distributions(table, tmp_path)
    titles = [axes.get_title(loc="left") for axes in saved["errors.png"].axes]
    assert any("sweep-a: 2 runs, 0 failed" in title for title in titles)
    assert any("sweep-b: 3 runs, 2 failed" in title for title in titles)


def test_a_scenario_whose_runs_all_failed_still_draws(tmp_path, saved):
    table = sweep_table({"sweep-a": [1e-4, 2e-4], "sweep-b": []}, failed={"sweep-b": 3})
    path = error_distributions(table, tmp_path)
    assert path == tmp_path / "errors.png" and path.stat().st_size > 5000
    texts = [text.get_text() for axes in saved["errors.png"].axes for text in axes.texts]
    assert "no positive finite errors" in texts


def test_a_table_without_positive_errors_still_draws(tmp_path):
    table = sweep_table({"sweep-a": []}, failed={"sweep-a": 2})
    assert error_distributions(table, tmp_path).stat().st_size > 5000
    assert failure_counts(table, tmp_path).stat().st_size > 5000
    assert metric_figure(table, tmp_path).stat().st_size > 5000


def test_errors_within_a_decade_get_distinct_axis_labels(tmp_path, monkeypatch):
    import matplotlib.figure
    seen = []
    monkeypatch.setattr(matplotlib.figure.Figure, "savefig",
                        lambda self, *a, **k: seen.append(self) or open(a[0], "wb").close())
    table = pd.DataFrame({"run_id": range(4), "scenario": ["s"] * 4, "status": [0] * 4,
                          "attitude_rms_error": [4.1e-3, 4.5e-3, 5.2e-3, 6.8e-3],
                          "position_rms_error": [1.01e-2, 1.02e-2, 1.03e-2, 1.015e-2]})
    error_distributions(table, tmp_path)
    figure = seen[-1]
    figure.canvas.draw()
    for panel in figure.axes:
        labels = [t.get_text() for t in panel.get_xticklabels() if t.get_text()]
        if labels:
            assert len(set(labels)) == len(labels), labels


def grid_table():
    """Two scenarios over a 3 x 2 grid of (gain, scale); scenario b's error is 10 x a's."""
    rows = []
    for scenario, factor in (("a", 1.0), ("b", 10.0)):
        for gain in (1.0, 2.0, 3.0):
            for scale in (0.5, 1.5):
                rows.append(dict(run_id=len(rows), scenario=scenario, status=0, outcome="ok",
                                 gain=gain, scale=scale,
                                 attitude_rms_error=factor * 1e-3 * gain * scale,
                                 position_rms_error=factor * 1e-4 * gain))
    rows[0].update(status=101, outcome="pitch_limit", attitude_rms_error=np.nan,
                   position_rms_error=np.nan)
    return pd.DataFrame(rows)


def test_a_grid_draws_a_line_per_scenario_through_the_median_of_each_value(tmp_path, saved):
    metric_figure(grid_table(), tmp_path)
    figure = saved["metrics.png"]
    top_left = figure.axes[0]                   # attitude error against gain
    assert top_left.get_xlabel() == "" and figure.axes[2].get_xlabel() == "gain"
    lines = [line for line in top_left.lines if line.get_label() in ("a (1 failed)", "b")]
    assert len(lines) == 2
    medians = {line.get_label(): line.get_ydata() for line in lines}
    # b at gain 2: the median of 10e-3 * 2 * {0.5, 1.5}; a at gain 1 has one run left
    np.testing.assert_allclose(medians["b"][1], 10e-3 * 2 * 1.0)
    np.testing.assert_allclose(medians["a (1 failed)"][0], 1e-3 * 1 * 1.5)


def test_a_random_sample_draws_every_run_as_a_point(tmp_path, saved):
    rng = np.random.default_rng(0)
    table = pd.DataFrame(dict(run_id=range(30), scenario="s", status=0, outcome="ok",
                              gain=rng.uniform(0, 1, 30),
                              attitude_rms_error=rng.uniform(1e-3, 2e-3, 30),
                              position_rms_error=rng.uniform(1e-4, 2e-4, 30)))
    metric_figure(table, tmp_path)
    [points] = saved["metrics.png"].axes[0].lines
    assert points.get_linestyle() == "None" and len(points.get_xdata()) == 30


def test_failures_are_counted_by_reason_per_scenario(tmp_path, saved):
    table = grid_table()
    table.loc[7, ["status", "outcome"]] = (-1, "invalid_input")
    failure_counts(table, tmp_path)
    panel = saved["failures.png"].axes[0]
    counts = {text.get_text() for text in panel.texts}
    assert counts == {"5", "1"}     # a: 5 ok, 1 pitch_limit; b: 5 ok, 1 invalid_input
    assert [t.get_text() for t in panel.get_legend().get_texts()] == [
        "ok", "invalid_input", "pitch_limit"]
    assert "2 of 12 failed" in panel.get_title()
