"""The online depth controller (docs/controller.md): buoyancy first, replanned from the measured state every step.

    >>> import hugtot
    >>> ctl = hugtot.Controller(hugtot.PAPER_VEHICLE, z_to=40.0)
    >>> fb_cmd, ft_cmd = ctl.step(0.0, z=0.0, w=0.0, f_buoyancy=0.0)

The controller's logic is the flow program derivations/flow/controller.py, printed for Python (hugtot_gen)
and for C (hugtot_controller_step); ``backend`` picks which one runs. Both keep their state in the fields
of hugtot_controller.
"""
from __future__ import annotations

import hugtot_gen
from hugtot_gen import _scalar

from . import backends
from .closed_loop import PAPER_GAINS, Gains
from .errors import HugtotError, ParameterError
from .vehicle import Vehicle, check_number

ASSISTS = {"none": hugtot_gen.ASSIST_NONE, "thruster": hugtot_gen.ASSIST_THRUSTER}
MODES = {int(m): m.name.lower() for m in hugtot_gen.Mode}


def check_setup(vehicle, gains, assist) -> None:
    """The nominal vehicle, the gains and the assist mode of a controller, checked (ParameterError)."""
    if not isinstance(vehicle, Vehicle):
        raise ParameterError("vehicle", "a hugtot.Vehicle", vehicle)
    if not isinstance(gains, Gains):
        raise ParameterError("gains", "a hugtot.Gains", gains)
    if assist not in ASSISTS:
        raise ParameterError("assist", "one of " + ", ".join(repr(a) for a in ASSISTS), assist)


class ControllerError(HugtotError, ValueError):
    """A step was refused (a non-finite measurement, a time that does not advance); the state is unchanged."""

    def __init__(self, code: int):
        self.code = code
        super().__init__(hugtot_gen.MESSAGES.get(code, f"error {code}"))


class Controller:
    """Online controller for the nominal ``vehicle`` toward ``z_to`` (m).

    step(t, z, w, f_buoyancy) takes the time (s, increasing), the measured depth (m), heave velocity (m/s)
    and the engine's present net buoyancy force (N), and returns (f_buoyancy_cmd, f_thrust_cmd) in N, both
    inside the nominal limits: the buoyancy within +-f_max, moving at most c_up and c_down over a step as
    long as the last, the thrust within |f_min|. assist 'none' (buoyancy first: the thruster only brakes and
    holds at the end) or 'thruster' (it also takes the disturbance against the move). gains: the lambda
    (1/s) of the final hold; the others are kept with it.
    """

    def __init__(self, vehicle: Vehicle, z_to: float, gains: Gains = PAPER_GAINS, assist: str = "none",
                 backend: str = "numpy"):
        check_setup(vehicle, gains, assist)
        z_to = check_number("z_to", z_to, 0, "m")
        self.vehicle, self.gains, self.z_to, self.assist = vehicle, gains, z_to, assist
        self.backend = backends.check_backend(backend)
        g = (gains.lam, gains.phi, gains.D, gains.eta)
        if backend == "c":
            m = backends._c()
            self._c = m
            self._state = m.ffi.new("hugtot_controller *")
            self._measured = m.ffi.new("hugtot_state *")
            self._out = m.ffi.new("double[2]")
            cg = m.ffi.new("hugtot_smc_gains *")
            for name, x in zip(hugtot_gen.GAINS_C_FIELDS, g):
                setattr(cg, name, x)
            code = m.lib.hugtot_controller_init(self._state, backends.c_vehicle(vehicle), cg, z_to, ASSISTS[assist])
        else:
            code, self._state = hugtot_gen.controller_init(vehicle.astuple(), g, z_to, ASSISTS[assist])
        if code == hugtot_gen.E_TARGET:
            raise ParameterError("z_to", hugtot_gen.MESSAGES[code].split(" must be ", 1)[-1], z_to)
        if code:
            raise ControllerError(code)

    def step(self, t: float, z: float, w: float, f_buoyancy: float) -> tuple[float, float]:
        """(f_buoyancy_cmd, f_thrust_cmd), N, for the measurements at time t; ControllerError if refused."""
        if self.backend == "c":
            m, st = self._c, self._measured
            st.z, st.w, st.f_buoyancy = z, w, f_buoyancy
            code = m.lib.hugtot_controller_step(self._state, t, st, self._out, self._out + 1)
            if code:
                raise ControllerError(code)
            return self._out[0], self._out[1]
        code, state, fb, ft = hugtot_gen.controller_step(self._state, t, z, w, f_buoyancy)
        if code:
            raise ControllerError(code)
        self._state = state
        return fb, ft

    @property
    def state(self) -> dict:
        """The controller's fields (hugtot_controller), by name: its configuration and what it has learnt."""
        if self.backend == "c":
            return {k: getattr(self._state, c) for k, c in zip(hugtot_gen.CONTROLLER_FIELDS,
                                                               hugtot_gen.CONTROLLER_C_FIELDS)}
        return dict(zip(hugtot_gen.CONTROLLER_FIELDS, self._state))

    @property
    def mode(self) -> str:
        """'cruise', 'slow' (buoyancy first: the engine braking ahead of the hold zone), 'brake' or 'hold'."""
        return MODES[int(self.state["mode"])]

    @property
    def d_hat(self) -> float:
        """The estimate of the lumped disturbance (current, swell, model error), N."""
        return float(self.state["d_hat"])

    @property
    def model(self) -> dict:
        """The model the controller plans, brakes and holds with: the nominal a (kg) and b (kg/m) as corrected
        by its online fit of the lumped force (docs/controller.md, "Fit the model"); buoyancy first the plans
        take it heavier and slicker by the fit's doubt."""
        fields = [self.state[k] for k in hugtot_gen.CONTROLLER_FIELDS]
        return {"a": float(_scalar.mass(*fields)), "b": float(_scalar.drag(*fields))}

    def __repr__(self):
        return (f"Controller(vehicle={self.vehicle.name or 'custom'}, z_to={self.z_to:g} m, assist={self.assist!r}, "
                f"mode={self.mode!r}, backend={self.backend!r})")
