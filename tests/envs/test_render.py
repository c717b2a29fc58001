"""``render_mode="rgb_array"``: frames of the vehicle, recorded by gymnasium's RecordVideo."""
import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")
import fwmav.envs  # noqa: E402,F401
from fwmav.envs.render import SIZE  # noqa: E402
from fwmav.errors import ConfigError  # noqa: E402


def test_frames_show_the_vehicle_where_the_state_puts_it():
    env = gymnasium.make("fwmav/Hover-v0", render_mode="rgb_array", duration=0.05)
    env.reset(seed=0)
    first = env.render()
    assert first.shape == (SIZE[1], SIZE[0], 3) and first.dtype == np.uint8
    assert first.std() > 10                                  # something is drawn
    for _ in range(40):
        env.step(np.full(env.action_space.shape, 0.5, dtype=np.float32))
    later = env.render()
    assert np.mean(np.any(first != later, axis=2)) > 0.001   # the vehicle moved on screen
    env.close()


def test_without_a_render_mode_render_returns_nothing_and_a_bad_one_is_refused():
    env = gymnasium.make("fwmav/Hover-v0", duration=0.01)
    env.reset(seed=0)
    assert env.unwrapped.render() is None
    with pytest.raises(ConfigError, match="rgb_array"):
        fwmav.envs.FwmavEnv(render_mode="ansi")


def test_check_env_passes_with_rendering():
    from gymnasium.utils.env_checker import check_env
    check_env(gymnasium.make("fwmav/Hover-v0", render_mode="rgb_array",
                             duration=0.05).unwrapped)


def test_record_video_writes_an_episode(tmp_path):
    pytest.importorskip("moviepy")
    from gymnasium.wrappers import RecordVideo
    env = RecordVideo(gymnasium.make("fwmav/Track-v0", render_mode="rgb_array",
                                     duration=0.1), str(tmp_path / "videos"), disable_logger=True,
                      episode_trigger=lambda episode: True)
    env.reset(seed=1)
    done = False
    while not done:
        _, _, terminated, truncated, _ = env.step(np.zeros(env.action_space.shape,
                                                           dtype=np.float32))
        done = terminated or truncated
    env.close()
    videos = list((tmp_path / "videos").glob("*.mp4"))
    assert len(videos) == 1 and videos[0].stat().st_size > 10_000


def test_the_flapping_plant_renders_its_wings():
    env = gymnasium.make("fwmav/Hover-v0", plant="flapping", render_mode="rgb_array",
                         duration=2 / 34)
    env.reset(seed=0)
    env.step(np.zeros(env.action_space.shape, dtype=np.float32))
    frame = env.render()
    wing = np.all(np.abs(frame.astype(int) - [247, 222, 170]) < 30, axis=2)  # their colour
    assert wing.sum() > 200
