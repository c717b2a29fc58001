"""examples/flapping/overlay.py, the figure and table of docs/flapping-results.md: it runs, and
its rows are the metrics of the runs it names."""
import importlib.util
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]


def test_overlay_draws_its_figure_and_prints_the_runs_metrics(tmp_path, capsys):
    spec = importlib.util.spec_from_file_location("overlay", ROOT / "examples" / "flapping" /
                                                  "overlay.py")
    overlay = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(overlay)
    figure = tmp_path / "overlay.png"
    overlay.main(["flapping-model-based", "--out", str(figure)])
    assert figure.stat().st_size > 10_000 and figure.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    rows = [line.strip("|").split("|") for line in capsys.readouterr().out.splitlines()
            if line.startswith("| flapping-model-based")]
    assert [r[1].strip() for r in rows] == ["flapping", "flapping-averaged"]
    from fwmav.analysis.metrics import tracking_metrics
    from fwmav.scenarios.model import load_scenario
    from fwmav.simulation import simulate
    for cells in rows:
        result = simulate(load_scenario("flapping-model-based",
                                        {"plant.model": cells[1].strip()}))
        metrics = {r["axis"]: r for r in tracking_metrics(result, 5.0, float(result.t[-1]))}
        for axis, cell in zip(overlay.TABLE, cells[2:]):      # printed to 2 digits
            m = metrics[axis]
            assert cell.strip() == f"{m['rms_error']:.2g}, {m['max_error']:.2g}", axis
            assert np.isfinite(m["rms_error"]) and m["rms_error"] > 0
