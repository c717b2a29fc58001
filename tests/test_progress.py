"""Progress on stderr: a bar on a terminal, a few plain lines in a log, nothing for transient bars."""
import subprocess
import sys

from fwmav import progress


def test_a_kept_bar_in_a_log_writes_a_line_per_tenth_and_a_last_line(capsys):
    with progress.bar(total=1000, desc="runs", unit="run") as bar:
        for _ in range(997):
            bar.update()
        bar.set_postfix(failed=3)
    lines = capsys.readouterr().err.splitlines()
    assert 10 <= len(lines) <= 11
    assert lines[0] == "runs: 100/1000 runs"
    assert lines[-1] == "runs: 997/1000 runs, failed=3"


def test_a_transient_bar_in_a_log_writes_nothing(capsys):
    with progress.bar(total=20.0, desc="paper-pd", unit="s sim", leave=False) as bar:
        for t in range(21):
            bar.n = t
            bar.refresh()
    assert capsys.readouterr().err == ""


def test_an_iterated_bar_counts_its_items_and_ends_with_their_number(capsys):
    assert list(progress.bar(iterable=[1, 2, 3], total=3, desc="figures")) == [1, 2, 3]
    assert capsys.readouterr().err.splitlines()[-1] == "figures: 3/3 its"


def test_in_a_log_tqdm_is_not_imported():
    code = ("import sys; from fwmav import progress\n"
            "with progress.bar(total=5, desc='x') as b: b.update(5)\n"
            "print('tqdm' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False" and out.stderr.strip() == "x: 5/5 its"
