"""``fwmav report``: one page that works offline, checked in a real browser (headless
Chromium) where one is installed; ``.ci/run`` installs it and sets FWMAV_REQUIRE_BROWSER."""
import json
import os
import re
import shutil
import subprocess

import numpy as np
import pytest

from fwmav.cli import main

pytest.importorskip("plotly")
BROWSER = shutil.which("chromium") or shutil.which("chromium-browser")
# Chromium as this machine's probe starts it: no network of its own, a fresh profile.
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--virtual-time-budget=20000"]
# Installed before the page's own scripts: every uncaught error and rejected promise is
# written into the DOM, which --dump-dom then prints.
CATCH = ("<script>window.__errors=[];addEventListener('error',function(e){__errors.push("
         "String(e.message))});addEventListener('unhandledrejection',function(e){__errors"
         ".push(String(e.reason))});addEventListener('load',function(){setTimeout(function()"
         "{document.body.setAttribute('data-errors',JSON.stringify(__errors))},0)});</script>")


@pytest.fixture(scope="module")
def sweep_dir(tmp_path_factory):
    base = tmp_path_factory.mktemp("sweep")
    spec = base / "spec.toml"
    spec.write_text('[sweep]\nscenarios = ["realistic-pd", "realistic-model-based"]\n'
                    'mode = "grid"\nduration = 0.3\n'
                    '[parameters."control.sample_rate"]\nvalues = [250.0, 500.0, 1000.0]\n')
    assert main(["sweep", str(spec), "--out", str(base / "out"), "--jobs", "1"]) == 0
    return base / "out"


def report(directory, tmp_path, *extra):
    out = tmp_path / f"{directory.name}.html"
    assert main(["report", str(directory), "--out", str(out), *extra]) == 0
    return out


def test_a_run_report_holds_its_manifest_metrics_and_every_signal_group(rigid_runs,
                                                                         tmp_path):
    page = report(rigid_runs[0], tmp_path).read_text()
    assert "Outcome: <b>ok</b>" in page and "paper-pd on unit" in page
    assert page.count('class="plotly-graph-div"') == 10    # the groups a rigid run records
    metrics = page.split("<h2>Metrics</h2>")[1].split("<h2>")[0]
    assert metrics.count("<tr>") == 1 + 6                  # a heading, a row per axis
    # offline: no element of the page loads anything from a network (scripts inline)
    markup = re.sub(r"<script>.*?</script>", "", page, flags=re.S)
    assert not re.search(r"""(src|href)=["']https?:""", markup)
    assert "<script src" not in markup and "<link" not in markup


def test_a_sweep_report_has_its_metrics_failures_and_runs(sweep_dir, tmp_path):
    page = report(sweep_dir, tmp_path).read_text()
    assert "6 runs of 2 scenarios, 2 failed" in page
    assert 'id="plot-failures"' in page and 'id="plot-attitude_rms_error"' in page
    assert page.count("<tr>") >= 6 + 1 and "invalid_input" in page


def test_an_animation_is_embedded_and_a_bad_one_refused(rigid_runs, tmp_path, capsys):
    from fwmav.analysis.animation import animate
    from fwmav.output import load
    gif = tmp_path / "a.gif"
    animate(load(rigid_runs[0]), gif, speed=1.0, fps=10)
    assert "data:image/gif;base64," in report(rigid_runs[0], tmp_path,
                                              "--animation", str(gif)).read_text()
    assert main(["report", str(rigid_runs[0]), "--out", str(tmp_path / "b.html"),
                 "--animation", str(tmp_path / "missing.mp4")]) == 2
    assert "--animation" in capsys.readouterr().err and not (tmp_path / "b.html").exists()


def test_a_directory_that_is_neither_is_refused(tmp_path, capsys):
    assert main(["report", str(tmp_path / "nowhere")]) == 2
    assert "not a directory" in capsys.readouterr().err


def browse(page, tmp_path):
    """The DOM after load, the errors the page raised and a screenshot, from Chromium."""
    harness = tmp_path / f"checked-{page.name}"
    harness.write_text(page.read_text().replace("<head>", "<head>" + CATCH, 1))
    profile = tmp_path / "profile"
    dom = subprocess.run([BROWSER, *FLAGS, f"--user-data-dir={profile}", "--dump-dom",
                          harness.as_uri()], capture_output=True, text=True, timeout=120)
    shot = tmp_path / f"{page.stem}.png"
    subprocess.run([BROWSER, *FLAGS, f"--user-data-dir={profile}", "--window-size=1200,1600",
                    f"--screenshot={shot}", harness.as_uri()], capture_output=True,
                   timeout=120)
    match = re.search(r'data-errors="([^"]*)"', dom.stdout)
    errors = json.loads(match.group(1).replace("&quot;", '"')) if match else None
    return dom.stdout, errors, shot


@pytest.mark.skipif(BROWSER is None and not os.environ.get("FWMAV_REQUIRE_BROWSER"),
                    reason="no Chromium here (.ci/run installs it)")
@pytest.mark.parametrize("which", ["run", "sweep"])
def test_chromium_draws_every_plot_of_the_page_without_a_script_error(which, rigid_runs,
                                                                      sweep_dir, tmp_path):
    assert BROWSER is not None, "FWMAV_REQUIRE_BROWSER is set and chromium is not installed"
    from PIL import Image
    page = report(rigid_runs[0] if which == "run" else sweep_dir, tmp_path)
    plots = page.read_text().count('class="plotly-graph-div"')
    dom, errors, shot = browse(page, tmp_path)
    assert errors == [], errors                  # the load handler ran, and nothing failed
    # plotly drew each figure: an SVG of its own with the traces in it
    assert dom.count('class="main-svg"') >= plots >= 5
    assert dom.count('class="scatterlayer') + dom.count('class="barlayer') >= plots
    with Image.open(shot) as image:
        pixels = np.asarray(image.convert("RGB"), dtype=float)
    assert pixels.std() > 20 and len(np.unique(pixels.reshape(-1, 3), axis=0)) > 200
