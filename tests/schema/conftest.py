"""Files for the schema tests: shipped scenarios with one change."""
import pytest

from fwmav.scenarios.model import DATA_DIR


@pytest.fixture
def scenario_file(tmp_path):
    """``scenario_file(name, old, new)``: a copy of a shipped scenario with one text replaced."""
    def make(name, old, new):
        text = (DATA_DIR / f"{name}.toml").read_text()
        assert old in text
        path = tmp_path / f"{name}.toml"
        path.write_text(text.replace(old, new, 1))
        return path
    return make
