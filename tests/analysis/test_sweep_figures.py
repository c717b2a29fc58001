"""Tests of the sweep figures: every scenario's distribution stays visible, failures draw."""

import numpy as np
import pandas as pd
import pytest

import fwmav.analysis.sweep_figures as sweep_figures
from fwmav.analysis.sweep_figures import error_distributions, failure_map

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
    assert failure_map(table, tmp_path).stat().st_size > 5000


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
