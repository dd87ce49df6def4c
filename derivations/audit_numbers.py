"""The paper case, computed when the audit is built: every number in the audit's tables comes from here.

Sources, all for the paper's vehicle and the 0 -> 40 m dive:
* the paper's printed values (Sec. 6.1), the only numbers typed in, as the paper prints them;
* the paper's recipe as hugtot computes it (derivations.paper, method='paper');
* hugtot's exact plan in double precision (the generated planner, hugtot.plan);
* the closed form at 30 digits with mpmath's Airy functions (derivations.reference.exact_plan);
* CasADi + IPOPT at N = 100 and 400 (hugtot.verify, the optional 'verify' extra);
* a 30-digit Taylor integration of the piecewise ODE under each plan's switching time.
"""
from __future__ import annotations

import dataclasses
import functools

import mpmath

from . import errata, paper, reference

#: Sec. 6.1 of the paper, as printed (the paper's own figures, not results of hugtot).
PRINTED = {"t2": 63.5238, "t3": 66.1899, "t4": 86.1899, "t5": 87.7597, "z3": 30.1475}
#: Sec. 6.1: "the peak velocity 0.587 m/s" and "w4 about 0.32 m/s", as printed.
PRINTED_ROUGH = {"w4": 0.32}
#: Rows of the paper-case table: quantity, unit.
QUANTITIES = (("t1", "s"), ("t2", "s"), ("t3", "s"), ("t4", "s"), ("t5", "s"), ("z1", "m"), ("z3", "m"), ("z4", "m"),
              ("w1", "m/s"), ("w3", "m/s"), ("w4", "m/s"))
CASADI_NODES = (100, 400)


@dataclasses.dataclass
class Column:
    """One source of the paper-case table: values by quantity (missing ones are not computed by it)."""

    title: str
    values: dict
    digits: int
    note: str = ""  # why the column is empty, if it is


def recipe_values() -> dict:
    rec = paper.paper_recipe()
    keys = ("t1", "t2", "t3", "t4", "t5", "z1", "z3", "z4", "w1", "w3", "w4")
    return {k: float(errata._num(rec[k], 20)) for k in keys}


def plan_values() -> dict:
    import hugtot

    tr = hugtot.plan(hugtot.PAPER_VEHICLE, 0.0, 40.0)
    return {k: float(getattr(tr, k)) for k, _ in QUANTITIES if getattr(tr, k, None) is not None}


def exact_values() -> dict:
    ex = reference.exact_plan()
    return {k: ex[k] for k in ("t1", "t3", "t4", "t5", "z1", "z3", "z4", "w1", "w3", "w4")}


def casadi_column(nodes: int) -> Column:
    """CasADi + IPOPT at ``nodes`` intervals, or an empty column that says why."""
    title = f"CasADi, $N={nodes}$"
    try:
        import hugtot
        from hugtot import verify
        res = verify.solve(hugtot.PAPER_VEHICLE, 0.0, 40.0, nodes=nodes)
    except Exception as exc:  # noqa: BLE001 - the optional extra is missing or the solver failed
        return Column(title, {}, 6, note=f"not computed: {type(exc).__name__}: {exc}")
    if res.status != "solved":
        return Column(title, {}, 6, note=f"not computed: IPOPT status {res.status}")
    return Column(title, {"t3": res.t3_numeric, "t4": res.t4_numeric, "t5": res.t_numeric}, 6,
                  note=f"IPOPT {res.status}; $t_3$ where its buoyancy starts to fall, $t_4$ the start of its thruster phase")


@functools.lru_cache(maxsize=None)
def paper_case() -> dict:
    """Every column of the paper-case table and the followed-schedule rows (computed once per process)."""
    exact = exact_values()
    columns = [Column("paper, printed", dict(PRINTED), 4),
               Column("paper's recipe, computed", recipe_values(), 4),
               Column("hugtot plan (float64)", plan_values(), 9),
               Column("30-digit closed form", exact, 10)]
    columns += [casadi_column(n) for n in CASADI_NODES]
    rec = columns[1].values
    follow = {"exact": reference.integrate_schedule(reference.PAPER, exact["t3"]),
              "paper": reference.integrate_schedule(reference.PAPER, rec["t3"])}
    return {"columns": columns, "exact": exact, "follow": follow}


def differences(case: dict) -> list[tuple[str, dict]]:
    """Each computed column minus the 30-digit closed form, quantity by quantity."""
    exact = case["exact"]
    out = []
    for col in case["columns"][1:]:
        if col.title.startswith("30-digit"):
            continue
        out.append((col.title, {k: float(v - exact[k]) for k, v in col.values.items() if k in exact}))
    return out


def mp(v, digits: int) -> str:
    """A number for a table cell."""
    if isinstance(v, mpmath.mpf):
        return mpmath.nstr(v, digits + 2, strip_zeros=False)
    return f"{v:.{digits}f}"
