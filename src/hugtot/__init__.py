"""hugtot: exact time-optimal depth control of hybrid underwater gliders.

    >>> import hugtot
    >>> traj = hugtot.plan(hugtot.PAPER_VEHICLE, 0.0, 40.0)
    >>> round(traj.t5, 4)
    87.7105
"""
import hugtot_gen

from .errors import HugtotError, ParameterError, PlanningError
from .planner import plan, plan_many
from .closed_loop import PAPER_GAINS, Gains, SimResult, simulate
from .controller import Controller, ControllerError
from .montecarlo import CampaignResult, campaign
from .trajectory import Sample, Trajectory
from .vehicle import PAPER_VEHICLE, Vehicle

__version__ = hugtot_gen.VERSION
__all__ = ["CampaignResult", "Controller", "ControllerError", "Gains", "HugtotError", "PAPER_GAINS", "PAPER_VEHICLE", "ParameterError", "PlanningError", "Sample",
           "SimResult", "Trajectory", "Vehicle", "campaign", "plan", "plan_many", "simulate"]
