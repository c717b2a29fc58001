"""The 3-D view: wings where the stroke and rotation put them, the body where its pose is."""
import math

import numpy as np
import pytest

from fwmav.analysis.scene import Scene, geometry, reach, wing_outline
from fwmav.vehicle.model import load_vehicle


@pytest.fixture(scope="module")
def shape():
    return geometry(load_vehicle("flapping-hummingbird"))


def test_the_geometry_is_the_vehicle_files_wing(shape):
    assert shape["wing"]["length"] == 0.07 and shape["wing"]["hinge"][1] == 13.95e-3
    assert shape["wingbeat_frequency"] == 34.0
    assert reach(shape) > 0.07
    assert geometry(load_vehicle("unit"))["wing"] is None


@pytest.mark.parametrize("side", [-1.0, 1.0])
@pytest.mark.parametrize("stroke, rotation", [(0.0, 0.0), (1.2, 0.0), (-0.9, 0.6)])
def test_a_wing_reaches_its_length_along_its_span_and_spans_its_area(shape, side, stroke,
                                                                      rotation):
    outline = wing_outline(shape, side, stroke, rotation)
    hinge = np.array(shape["wing"]["hinge"]) * [1.0, side, 1.0]
    span = np.array([math.sin(stroke), side * math.cos(stroke), 0.0])     # frames.py
    tip = outline[len(outline) // 2 - 1]
    np.testing.assert_allclose(tip, hinge + 0.07 * span, atol=1e-12)
    # The planform lies in the plane of span and chord, with the area R c̄ of a half ellipse
    # (the polygon through 12 points a little less).
    chord = np.array([math.sin(rotation) * math.cos(stroke),
                      -side * math.sin(rotation) * math.sin(stroke), math.cos(rotation)])
    u, v = (outline - hinge) @ span, (outline - hinge) @ chord
    np.testing.assert_allclose(outline - hinge, np.outer(u, span) + np.outer(v, chord),
                               atol=1e-12)
    area = 0.5 * abs(np.dot(u, np.roll(v, 1)) - np.dot(v, np.roll(u, 1)))
    assert 0.93 * 0.07 * 0.021212 < area <= 0.07 * 0.021212


def test_the_left_and_right_wings_are_mirror_images(shape):
    left = wing_outline(shape, -1.0, 0.7, 0.3)
    right = wing_outline(shape, 1.0, 0.7, 0.3)
    np.testing.assert_allclose(left * [1, -1, 1], right, atol=1e-15)


def changed_pixels(a, b):
    return np.argwhere(np.any(a != b, axis=2))


def test_the_wings_beat_and_the_body_moves_on_screen(shape):
    scene = Scene(shape, np.zeros(3), np.array([0.05, 0.0, 0.0]), size=(320, 240))
    rest = scene.draw([0, 0, 0], [0, 0, 0], wings=[0, 0, 0, 0])
    assert rest.shape == (240, 320, 3) and rest.dtype == np.uint8
    forward = scene.draw([0, 0, 0], [0, 0, 0], wings=[1.0, 1.0, 0.5, 0.5])
    assert len(changed_pixels(rest, forward)) > 500
    again = scene.draw([0, 0, 0], [0, 0, 0], wings=[0, 0, 0, 0])
    assert np.array_equal(rest, again)                      # a frame depends on its pose only
    moved = scene.draw([0, 0, 0], [0.05, 0.0, 0.0], wings=[0, 0, 0, 0])
    # 5 cm along x (forward) moves the drawing to the right of the picture (azimuth −55°)
    shift = np.argwhere(np.any(moved != 255, axis=2)).mean(axis=0) - \
        np.argwhere(np.any(rest != 255, axis=2)).mean(axis=0)
    assert shift[1] > 5


def test_a_rolled_body_is_drawn_otherwise_than_a_level_one(shape):
    scene = Scene(shape, np.zeros(3), np.zeros(3), size=(320, 240))
    level = scene.draw([0, 0, 0], [0, 0, 0])
    rolled = scene.draw([0.6, 0, 0], [0, 0, 0])
    assert len(changed_pixels(level, rolled)) > 300
