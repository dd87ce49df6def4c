"""The vehicle: heave parameters of eq. (2) and the actuator limits (SPEC section 1). SI units."""
from __future__ import annotations

import dataclasses
import math
import numbers
import pathlib

import hugtot_gen

from .errors import ParameterError

#: name -> (description with unit, unit): the fields of hugtot_vehicle, in their C order (derivations/layouts.py)
PARAMETERS = {name: (f"{doc}, {unit}", unit)
              for name, doc, unit in zip(hugtot_gen.VEHICLE_FIELDS, hugtot_gen.VEHICLE_DOCS, hugtot_gen.VEHICLE_UNITS)}
#: optional string keys of a vehicle file's [vehicle] table, beside the parameters
TOML_LABELS = ("name", "notes")
#: The range over which every target is tested and which it enforces (derivations/layouts.py, rendered
#: into hugtot_gen and hugtot.h): name -> (low, high); 'ramp' bounds the ramp times f_max/c_up, f_max/c_down (s).
TESTED_RANGE = {name.lower(): (lo, hi) for name, (lo, hi, _, _) in hugtot_gen.RANGES.items()}


def check_number(name: str, value, sign: int = 0, unit: str = "") -> float:
    """A finite float of the given sign (+1: > 0, -1: < 0, 0: any), else ParameterError.

    Only real numbers are taken: a str ("2.5") or a bool (True) is refused, not converted.
    """
    if sign == 0 and value.__class__ is float and value - value == 0.0:  # fast path: a finite float
        return value
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        v = math.nan
    else:
        try:
            v = float(value)
        except (TypeError, ValueError, OverflowError):  # e.g. an int beyond the float range
            v = math.nan
    valid = {1: "a finite number > 0", -1: "a finite number < 0", 0: "a finite number"}[sign]
    if unit:
        valid += f" {unit}"
    if not math.isfinite(v) or (sign > 0 and not v > 0) or (sign < 0 and not v < 0):
        raise ParameterError(name, valid, value)
    return v


def check_range(name: str, value: float, lo: float, hi: float, unit: str = "", shown=None) -> float:
    """value itself if lo <= value <= hi, else a ParameterError naming the parameter and the range."""
    if not lo <= value <= hi:
        raise ParameterError(name, f"in [{lo:g}, {hi:g}]{' ' + unit if unit else ''} (the tested range)",
                             value if shown is None else shown)
    return value


@dataclasses.dataclass(frozen=True)
class Vehicle:
    """Heave model a w' + b |w| w = f + d with actuator limits; every field SI and validated."""

    a: float
    b: float
    f_max: float
    f_min: float
    c_up: float
    c_down: float
    name: str = dataclasses.field(default="", compare=False)  # a label, e.g. from a vehicle file
    notes: str = dataclasses.field(default="", compare=False, repr=False)  # free text: where the numbers come from

    def __post_init__(self):
        raw = {name: getattr(self, name) for name in PARAMETERS}
        for name, (_, unit) in PARAMETERS.items():
            try:
                value = check_number(name, raw[name], 0, unit)
            except ParameterError:
                value = math.nan  # not a finite number: refused below, with its range
            object.__setattr__(self, name, value)
        values = tuple(getattr(self, name) for name in PARAMETERS)
        # the generated planner's own check decides (one rule on every target); the message adds the range
        code = hugtot_gen._scalar.validate_vehicle(*values)
        if code != 0:
            name = hugtot_gen.ERROR_NAMES[code].lower()
            raise ParameterError(name, self._range_text(name), raw[name])
        for label in TOML_LABELS:
            if not isinstance(getattr(self, label), str):
                raise ParameterError(label, "a string", getattr(self, label))
        # the argument tuple of the generated planner, built once (plan() runs in control loops), and the
        # C backend's struct, built on its first use
        object.__setattr__(self, "_tuple", values)
        object.__setattr__(self, "_c_struct", None)

    def _range_text(self, name: str) -> str:
        """What the tested range asks of one parameter (a rate through its ramp time f_max/c)."""
        if name in ("c_up", "c_down"):
            lo, hi = TESTED_RANGE["ramp"]
            f = self.f_max
            return (f"such that the ramp time f_max/{name} is in [{lo:g}, {hi:g}] s, i.e. in "
                    f"[{f / hi:.6g}, {f / lo:.6g}] N/s for f_max = {f:g} N")
        lo, hi = TESTED_RANGE[name]
        return f"in [{lo:g}, {hi:g}] {PARAMETERS[name][1]} (the tested range)"

    def astuple(self) -> tuple[float, ...]:
        return self._tuple

    def __reduce__(self):  # the parameters and labels rebuild it (the C struct is per process)
        return (Vehicle, self._tuple + (self.name, self.notes))

    def replace(self, **changes) -> "Vehicle":
        return dataclasses.replace(self, **{k: v for k, v in changes.items() if v is not None})

    @property
    def ramp_up_time(self) -> float:
        return self.f_max / self.c_up

    @property
    def ramp_down_time(self) -> float:
        return self.f_max / self.c_down

    @classmethod
    def from_toml(cls, path) -> "Vehicle":
        """Read the six parameters (numbers, SI units) and the optional name and notes (strings) under [vehicle].

        See examples/vehicles/paper.toml. Unknown keys are refused (a misspelt key would otherwise be ignored).
        """
        import tomllib

        p = pathlib.Path(path)
        try:
            data = tomllib.loads(p.read_text())
        except FileNotFoundError:
            raise ParameterError("vehicle", "a readable TOML file", str(path)) from None
        except tomllib.TOMLDecodeError as exc:
            raise ParameterError("vehicle", f"valid TOML ({exc})", str(path)) from None
        table = data.get("vehicle")
        if not isinstance(table, dict):
            raise ParameterError("vehicle", "a TOML file with a [vehicle] table", str(path))
        keys = (*PARAMETERS, *TOML_LABELS)
        unknown = set(table) - set(keys)
        if unknown:
            raise ParameterError(f"vehicle.{sorted(unknown)[0]}", f"one of {', '.join(keys)}")
        missing = [k for k in PARAMETERS if k not in table]
        if missing:
            raise ParameterError(f"vehicle.{missing[0]}", "given in the [vehicle] table")
        try:
            return cls(**{k: table[k] for k in keys if k in table})
        except ParameterError as exc:  # say which file and table the bad value is in
            raise ParameterError(f"vehicle.{exc.parameter} in {p}", exc.valid, exc.value) from None


#: The paper's vehicle (Table 2, Sec. 6): c_up = c_down = f_max/20.
PAPER_VEHICLE = Vehicle(a=50.5, b=10.0, f_max=3.43, f_min=-10.0, c_up=0.1715, c_down=0.1715, name="paper")
