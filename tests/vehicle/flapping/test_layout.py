"""The flapping vehicle file and the flat arrays the body wrench reads."""
import numpy as np
import pytest

from fwmav.config import read_toml
from fwmav.errors import ConfigError
from fwmav.vehicle.flapping.parts import rest_totals
from fwmav.vehicle.flapping.layout import (CYCLE, CYCLE_OFFSET, CYCLE_SIZE, GEOMETRY,
                                           GEOMETRY_OFFSET, GEOMETRY_SIZE, G_HINGE,
                                           cycle_from_commands, pack_geometry)
from fwmav.vehicle.model import DATA_DIR, load_vehicle, vehicle_from_dict

from flapping_cases import TABLE, VEHICLE


@pytest.mark.parametrize("declaration, offset, size", [(GEOMETRY, GEOMETRY_OFFSET, GEOMETRY_SIZE),
                                                       (CYCLE, CYCLE_OFFSET, CYCLE_SIZE)])
def test_offsets_follow_the_declaration_without_gaps_or_overlaps(declaration, offset, size):
    at = 0
    for name, n, meaning in declaration:
        assert offset[name] == at and n >= 1 and meaning
        at += n
    assert at == size


def test_the_packed_geometry_holds_every_value_of_the_table():
    g = pack_geometry(VEHICLE)
    assert g.shape == (GEOMETRY_SIZE,) and np.isfinite(g).all()
    at = GEOMETRY_OFFSET
    assert g[at["LENGTH"]] == TABLE.wing.length
    assert list(g[at["RADIUS_MOMENTS"]:at["RADIUS_MOMENTS"] + 4]) == TABLE.wing.radius_moments
    np.testing.assert_array_equal(g[G_HINGE:G_HINGE + 3],
                                  np.subtract(TABLE.wing.hinge, TABLE.centre_of_mass))
    assert g[at["SPAR_MASS"]] == TABLE.leading_edge.mass


def test_the_hummingbird_is_flappys_geometry_turned_into_the_body_frame():
    # Flappy's hinges (0, ±13.95, 18.99) mm, z up and y left: the right wing at +y, above (−z)
    assert TABLE.wing.hinge == pytest.approx([0.0, 13.95e-3, -18.9913e-3])
    assert VEHICLE.mass == pytest.approx(10.9067e-3 + 2 * (0.7081e-3 + 0.0626e-3))
    # [vehicle] inertia: Flappy's torso and the wings' parts at rest, about their centre
    np.testing.assert_allclose(VEHICLE.inertia, rest_totals(TABLE)[2], rtol=0, atol=1e-12)
    assert VEHICLE.inertia[0, 0] > 1.3 * TABLE.torso.inertia[0][0]    # the wings' 31 %


def test_the_split_cycle_and_differential_go_to_the_wings_with_opposite_signs():
    c = cycle_from_commands(0.0, 34.0, 2.0, 0.7, 3.0, differential=0.2, split_cycle=0.1)
    left, right = CYCLE_OFFSET["LEFT"], CYCLE_OFFSET["RIGHT"]
    assert (c[left], c[right]) == pytest.approx((2.1, 1.9))
    assert (c[left + 2], c[right + 2]) == pytest.approx((0.4, 0.6))


def test_a_vehicle_without_wings_is_refused_by_name():
    with pytest.raises(ConfigError, match="hummingbird-robot: has no \\[vehicle.flapping\\]"):
        pack_geometry(load_vehicle("hummingbird-robot"))


def test_parts_that_do_not_add_up_to_the_mass_are_refused():
    data = read_toml(DATA_DIR / "flapping-hummingbird.toml")
    data["vehicle"]["flapping"]["torso"]["mass"] = 11.5e-3
    with pytest.raises(ConfigError, match="torso.mass \\+ 2 x"):
        vehicle_from_dict(data, "v.toml")


@pytest.mark.parametrize("table, key, value, words", [
    ("wing", "radius_moments", [0.99, 0.45, 0.28], "at least 4"),
    ("wing", "chord_moments", [1.0, -0.4, 0.2], "must be positive"),
    ("membrane", "inertia", [1e-9, -1e-9, 1e-9], "must be positive semi-definite"),
    (None, "coefficients", "sane", "'flappy' or 'dickinson-1999'"),
    (None, "added_mass", 1, "true or false"),
])
def test_bad_values_in_the_flapping_table_are_refused_with_the_key(table, key, value, words):
    data = read_toml(DATA_DIR / "flapping-hummingbird.toml")
    target = data["vehicle"]["flapping"] if table is None else data["vehicle"]["flapping"][table]
    target[key] = value
    with pytest.raises(ConfigError) as exc:
        vehicle_from_dict(data, "v.toml")
    assert key in str(exc.value) and words in str(exc.value), str(exc.value)
