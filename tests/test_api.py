"""The commands as functions: ``fwmav.simulate(params=…)``, ``fwmav.check``,
``fwmav.reproduce`` and ``fwmav.sweep`` give what the commands give."""
import numpy as np
import pandas as pd
import pytest

import fwmav
from fwmav.cli import main
from fwmav.errors import ConfigError
from fwmav.scenarios.model import load_scenario


def test_params_set_fields_as_param_does(tmp_path):
    by_params = fwmav.simulate("paper-pd", "unit", params={"attitude.Kp": 50000.0},
                               duration=0.1)
    loaded = fwmav.simulate(load_scenario("paper-pd", {"attitude.Kp": 50000.0}), "unit",
                            duration=0.1)
    plain = fwmav.simulate("paper-pd", "unit", duration=0.1)
    assert np.array_equal(by_params["u_roll"], loaded["u_roll"])
    assert not np.array_equal(by_params["u_roll"], plain["u_roll"])
    assert by_params.label == "paper-pd [attitude.Kp=5e+04]"
    with pytest.raises(ConfigError, match="no field 'attitude.K_p'"):
        fwmav.simulate("paper-pd", "unit", params={"attitude.K_p": 1.0})
    with pytest.raises(ConfigError, match="a Scenario object is already loaded"):
        fwmav.simulate(load_scenario("paper-pd"), params={"attitude.Kp": 1.0})


def test_check_is_the_report_of_fwmav_check(capsys):
    report = fwmav.check("paper-model-based", "unit")
    assert main(["check", "paper-model-based", "--vehicle", "unit"]) in (0, 1)
    assert capsys.readouterr().out.strip() == report.format().strip()


def test_reproduce_runs_the_four_scenarios_of_a_set():
    results = fwmav.reproduce("paper", "unit", duration=0.05)
    assert list(results) == ["paper-pd", "paper-model-based", "paper-nn-full-state",
                             "paper-nn-output-feedback"]
    assert all(r.succeeded and r.vehicle == "unit" for r in results.values())
    with pytest.raises(ConfigError, match="give one of paper, realistic"):
        fwmav.reproduce("papers")


def test_sweep_returns_the_table_of_fwmav_sweep(tmp_path):
    spec = tmp_path / "spec.toml"
    spec.write_text('[sweep]\nscenarios = ["realistic-pd"]\nmode = "grid"\nduration = 0.2\n'
                    '[parameters."control.sample_rate"]\nvalues = [500.0, 1000.0]\n')
    table = fwmav.sweep(spec, tmp_path / "api", jobs=1)
    assert main(["sweep", str(spec), "--out", str(tmp_path / "cli"), "--jobs", "1"]) == 0
    cli = pd.read_parquet(tmp_path / "cli" / "results.parquet")
    columns = [c for c in table.columns if c != "wall_time"]
    pd.testing.assert_frame_equal(table[columns].reset_index(drop=True),
                                  cli[columns].reset_index(drop=True))


def test_fwmav_sweep_is_the_function_whether_or_not_its_package_was_imported(tmp_path):
    import importlib
    import fwmav.sweep.runner  # noqa: F401  (binds fwmav.sweep to the package)
    assert callable(fwmav.sweep) and importlib.import_module("fwmav.sweep") is fwmav.sweep
    with pytest.raises(ConfigError, match="--jobs must be a positive integer"):
        fwmav.sweep(tmp_path / "none.toml", tmp_path / "o", jobs=0)
