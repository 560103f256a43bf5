"""smc.design(): the CLI's design.json to the last digit, and the design's own identities."""
import json

import numpy as np
import pytest

import smc
from conftest import EXAMPLES

EXAMPLE2 = EXAMPLES / "example2.toml"


def cli_design(run_cli, *args):
    return json.loads(run_cli("design", *args, "--json").stdout)


def assert_json_matrix(array, rows):
    """`array` holds exactly the numbers of the JSON rows (no tolerance)."""
    assert np.array_equal(np.asarray(array), np.array(rows, dtype=float).reshape(np.shape(array)))


def test_design_of_example2_is_the_clis_to_the_last_digit(run_cli):
    d = smc.design(EXAMPLE2)
    cli = cli_design(run_cli, EXAMPLE2)
    # config_source is the file name as given; everything else is the design itself.
    assert {k: v for k, v in d.json.items() if k != "config_source"} == \
        {k: v for k, v in cli.items() if k != "config_source"}
    for name, array in (("K", d.K), ("G", d.G), ("L", d.L), ("T", d.regular_form.T),
                        ("B2", d.regular_form.B2), ("G_unit", d.G_unit)):
        assert_json_matrix(array, cli[name])


def test_the_embedded_default_text_and_dict_forms_give_the_same_design():
    import tomllib
    text = EXAMPLE2.read_text()
    by_file = smc.design(EXAMPLE2)
    for d in (smc.design(), smc.design(text), smc.design(tomllib.loads(text))):
        assert np.array_equal(d.K, by_file.K) and np.array_equal(d.L, by_file.L)
        assert np.array_equal(d.law.matrices["P1"], by_file.law.matrices["P1"])


def test_keyword_overrides_are_the_clis_set(run_cli):
    d = smc.design(EXAMPLE2, **{"reaching.rho": 4.5}, surface__Q="identity")
    cli = cli_design(run_cli, EXAMPLE2, "--set", "reaching.rho=4.5")
    assert d.law.scalars["rho"] == 4.5
    assert {k: v for k, v in d.json.items() if k != "config_source"} == \
        {k: v for k, v in cli.items() if k != "config_source"}


def test_none_removes_a_key_as_unset_does(run_cli):
    poles = [-1.0, -1.5, -2.0, -2.5, -3.0, -3.5]
    d = smc.design(EXAMPLE2, **{"surface.designer": "pole_placement", "surface.poles": poles,
                                "surface.Q": None})
    cli = cli_design(run_cli, EXAMPLE2, "--unset", "surface.Q", "--set",
                     "surface.designer=pole_placement", "--set", f"surface.poles={poles}")
    assert_json_matrix(d.K, cli["K"])
    np.testing.assert_allclose(np.sort(d.sliding_poles.real), np.sort(poles), rtol=1e-9)


def test_design_identities_hold(aircraft_reference):
    d = smc.design(EXAMPLE2)
    A, B, G = d.A, d.B, d.G
    GB = G @ B
    np.testing.assert_allclose(d.G_unit, np.linalg.solve(GB, G), rtol=1e-12, atol=1e-14)
    # The reaching identity G (A + B L) = Phi G.
    assert np.linalg.norm(G @ (A + B @ d.L) - d.Phi @ G) <= 1e-10 * np.linalg.norm(G @ A)
    rf = d.regular_form
    np.testing.assert_allclose(np.sort_complex(np.linalg.eigvals(rf.A11 - rf.A12 @ d.K)),
                               np.sort_complex(d.sliding_poles), rtol=1e-10)
    # Octave's invariants of example 2 (tests/data/aircraft.json): signs are not unique.
    ref = aircraft_reference["example2"]
    np.testing.assert_allclose(d.G_unit, np.array(ref["G_unit"]), rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(d.L, np.array(ref["L"]), rtol=1e-9, atol=1e-10)
    poles = np.array([complex(re, im) for re, im in ref["sliding_poles"]])
    np.testing.assert_allclose(np.sort_complex(d.sliding_poles), np.sort_complex(poles),
                               rtol=1e-9)


def test_the_numpy_matrices_are_the_json_numbers():
    d = smc.design()
    for name in ("K", "G", "L", "G_unit"):
        assert_json_matrix(getattr(d, name), d.json[name])
    for name, value in d.law.matrices.items():
        if name in d.json:
            assert_json_matrix(value, d.json[name])
    assert d.reaching_law == d.json["reaching_law"] == "unit_vector"


def test_a_configuration_that_names_no_component_takes_the_defaults():
    assert set(smc.DEFAULTS) == {"designer", "law", "smoothing", "integrator"}
    d = smc.design(surface={"designer": None}, reaching={"law": None})
    assert d.reaching_law == d.json["reaching_law"] == smc.DEFAULTS["law"]
    assert d.designer == smc.DEFAULTS["designer"]


@pytest.mark.parametrize("config", [None, str(EXAMPLE2)])
def test_a_design_repr_names_its_parts(config):
    assert "lqr" in repr(smc.design(config))


def test_complex_poles_are_given_as_python_complex_numbers(run_cli):
    poles = [-1 + 1j, -1 - 1j, -2.0, -3.0, -4.0, -5.0]
    d = smc.design(EXAMPLE2,
                   surface=smc.replace({"designer": "pole_placement", "poles": np.array(poles)}))
    cli = cli_design(run_cli, EXAMPLE2, "--unset", "surface", "--set",
                     "surface={designer = 'pole_placement', poles = [[-1.0, 1.0], -2, -3, -4, -5]}")
    assert_json_matrix(d.K, cli["K"])
    np.testing.assert_allclose(np.sort_complex(d.sliding_poles), np.sort_complex(poles), rtol=1e-9)
