"""The vehicle's types are strict (a str or a bool is not a number) and vehicle files carry a name and notes."""
import fractions

import numpy as np
import pytest

from conftest import ROOT
from hugtot import PAPER_VEHICLE, ParameterError, Vehicle

PAPER = {k: getattr(PAPER_VEHICLE, k) for k in ("a", "b", "f_max", "f_min", "c_up", "c_down")}
TABLE = "a = 50.5\nb = 10\nf_max = 3.43\nf_min = -10\nc_up = 0.1715\nc_down = 0.1715\n"


@pytest.mark.parametrize("field", list(PAPER))
@pytest.mark.parametrize("value", ["2.5", True, False, np.bool_(True), None, [1.0], b"1", 1 + 0j])
def test_non_numbers_are_refused_not_converted(field, value):
    with pytest.raises(ParameterError) as exc:
        Vehicle(**{**PAPER, field: value})
    assert exc.value.parameter == field


@pytest.mark.parametrize("value", [50, np.float64(50.5), np.int32(50), fractions.Fraction(101, 2)])
def test_real_numbers_of_any_type_are_taken(value):
    v = Vehicle(**{**PAPER, "a": value})
    assert v.a == float(value) and type(v.a) is float


def test_example_vehicle_file_is_the_paper_vehicle():
    v = Vehicle.from_toml(ROOT / "examples" / "vehicles" / "paper.toml")
    assert v == PAPER_VEHICLE
    assert v.name == "paper" and "Table 2" in v.notes


def test_vehicle_file_name_and_notes(tmp_path):
    f = tmp_path / "v.toml"
    f.write_text('[vehicle]\nname = "glider 7"\nnotes = "tank test, 2026"\n' + TABLE)
    v = Vehicle.from_toml(f)
    assert (v.name, v.notes) == ("glider 7", "tank test, 2026")
    assert v == PAPER_VEHICLE  # the labels do not take part in the comparison
    assert v.replace(f_max=4.0).name == "glider 7"


@pytest.mark.parametrize("line,key", [('a = "50.5"', "a"), ("a = true", "a"), ("f_min = false", "f_min"),
                                      ("b = nan", "b"), ("c_up = [0.1]", "c_up"), ("name = 3", "name"),
                                      ("notes = true", "notes"), ("mass = 50", "mass")])
def test_vehicle_file_types_are_strict(tmp_path, line, key):
    rows = [r for r in TABLE.splitlines() if not r.startswith(line.split(" ")[0] + " ")]
    f = tmp_path / "v.toml"
    f.write_text("[vehicle]\n" + "\n".join(rows + [line]) + "\n")
    with pytest.raises(ParameterError) as exc:
        Vehicle.from_toml(f)
    assert f"vehicle.{key}" in exc.value.parameter
