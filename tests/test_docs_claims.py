"""The claims check of the docs (benchmarks/check_docs.py): numbers compared at their printed
digits, a number edited by hand found, and the cheap claims holding on the docs as shipped."""
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "benchmarks"))
import check_docs  # noqa: E402


def test_printed_numbers_carry_the_unit_of_their_last_digit():
    assert check_docs.printed_numbers("0.84 / 2.6 / 1.07") == [(0.84, 0.01), (2.6, 0.1),
                                                                (1.07, 0.01)]
    (value, unit), = check_docs.printed_numbers("1.4e-3")
    assert value == 1.4e-3 and unit == pytest.approx(1e-4)
    assert check_docs.printed_numbers("−11, ×1.15") == [(-11.0, 1.0), (1.15, 0.01)]
    assert check_docs.printed_numbers("168.1 ± 0.6") == [(168.1, 0.1), (0.6, 0.1)]


def test_a_number_drifts_beyond_half_a_unit_of_its_last_printed_digit():
    assert not check_docs.drifted_cell("0.0044", [0.00441788])
    assert not check_docs.drifted_cell("0.0044", [0.00444999])
    assert check_docs.drifted_cell("0.0044", [0.00445001])
    assert check_docs.drifted_cell("0.84 / 0.84", [0.84])            # a number missing
    assert check_docs.drifted_cell("ok 5", "ok 4") and not check_docs.drifted_cell("ok 5", "ok 5")
    assert not check_docs.drifted_cell("9.3 V", None)     # a value quoted, not measured


def test_marked_tables_are_read_without_their_header():
    text = "x\n<!-- measured: t -->\n\n| a | b |\n|---|---|\n| r1 | 1.5 |\n| r2 | 2 |\n\nafter\n"
    assert check_docs.tables(text) == {"t": (2, [["r1", "1.5"], ["r2", "2"]])}


def test_a_table_without_its_claim_and_a_claim_without_its_table_are_problems(tmp_path):
    (tmp_path / "docs").mkdir()
    doc = tmp_path / "docs" / "realistic-results.md"
    doc.write_text("<!-- measured: nobody -->\n\n| a | b |\n|---|---|\n| r | 1 |\n")
    log = []
    claim = check_docs.Claim("realistic-errors", "docs/realistic-results.md", "cmd",
                             lambda: {"r": [[1.0]]})
    assert check_docs.check([claim], log=log.append, root=tmp_path) == 2
    assert any("'nobody' has no claim" in line for line in log)
    assert any("no table marked <!-- measured: realistic-errors -->" in line for line in log)


@pytest.fixture(scope="module")
def realistic():
    return check_docs.realistic_errors()


def test_the_realistic_results_table_holds_and_a_number_edited_by_hand_is_found(realistic):
    text = (ROOT / "docs" / "realistic-results.md").read_text()
    _, rows = check_docs.tables(text)["realistic-errors"]
    assert [r[0] for r in rows] == list(realistic)
    assert not any(drifted for *_, drifted in check_docs.compare(rows, realistic))
    row = "| realistic-model-based | "
    edited = text.replace(row + "0.0044 /", row + "0.0045 /")
    assert edited != text
    _, rows = check_docs.tables(edited)["realistic-errors"]
    drifted = [key for key, *_, d in check_docs.compare(rows, realistic) if d]
    assert drifted == ["realistic-model-based"]


def test_every_cheap_claim_of_the_docs_holds(capsys):
    cheap = [c for c in check_docs.CLAIMS if c.cheap]
    assert cheap
    assert check_docs.check(cheap) == 0, capsys.readouterr().out
