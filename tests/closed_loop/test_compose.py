"""The generated loops: a loop not yet compiled is announced before numba compiles it."""


def test_a_loop_not_yet_compiled_is_announced_and_the_first_run_after_installing_said(
        tmp_path, monkeypatch):
    from fwmav.closed_loop import compose
    said = []
    monkeypatch.setattr(compose, "announce", said.append)
    monkeypatch.setattr(compose.cache, "directory", lambda: tmp_path)
    compose._announce({"attitude": "pd", "position": "model-based"})
    assert said[-1].startswith("compiling fwmav and the closed loop of attitude pd, position "
                               "model-based (first run after installing only")
    (tmp_path / "numba" / "engine").mkdir(parents=True)
    (tmp_path / "numba" / "engine" / "f-1.py311.nbi").write_bytes(b"")
    compose._announce({"attitude": "pd"})
    assert said[-1].startswith("compiling the closed loop of attitude pd (first run of these "
                               "components only")
