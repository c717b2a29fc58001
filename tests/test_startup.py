"""What a single run loads: the path of `fwmav simulate` leaves out the heavy optional imports."""
import subprocess
import sys


def test_fwmav_simulate_without_figures_imports_neither_pandas_nor_tqdm_nor_matplotlib(tmp_path):
    code = ("import sys\nfrom fwmav.cli import main\n"
            f"code = main(['simulate', 'paper-pd', '--duration', '0.1', '--no-figures', '--out', "
            f"{str(tmp_path / 'o')!r}])\n"
            "print(code, sorted(m for m in ('pandas', 'tqdm', 'matplotlib') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=600)
    assert out.stdout.splitlines()[-1].split() == ["0", "[]"], out.stderr
    assert (tmp_path / "o" / "timeseries.csv").is_file()


def test_sweep_help_shows_a_spec_and_points_to_the_file_formats(capsys):
    from fwmav.cli import main
    try:
        main(["sweep", "--help"])
    except SystemExit as exc:
        assert exc.code == 0
    text = capsys.readouterr().out
    assert "[sweep]" in text and "samples" in text and "docs/file-formats.md" in text


def test_the_fwmav_process_freezes_its_objects_before_the_interpreter_ends(tmp_path):
    # The interpreter's final collections would walk numba's registries (0.15-0.2 s a
    # process); a command run as the process (argv=None) freezes them, and still writes.
    code = ("import gc, sys\nfrom fwmav.cli import main\n"
            f"sys.argv = ['fwmav', 'simulate', 'paper-pd', '--duration', '0.1', '--out', "
            f"{str(tmp_path / 'o')!r}]\n"
            "before = gc.get_freeze_count()\ncode = main()\n"
            "print(code, before, gc.get_freeze_count() > 0)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=600)
    assert out.stdout.splitlines()[-1].split() == ["0", "0", "True"], out.stderr
    assert (tmp_path / "o" / "timeseries.csv").stat().st_size > 0
