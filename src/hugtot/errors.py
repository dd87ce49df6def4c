"""Errors of the hugtot runtime: each names the parameter and its valid range."""
from __future__ import annotations


class HugtotError(Exception):
    """Base class of hugtot's errors."""


class ParameterError(HugtotError, ValueError):
    """A parameter is missing, not finite or outside its valid range."""

    def __init__(self, parameter: str, valid: str, value=None):
        self.parameter = parameter
        self.valid = valid
        self.value = value
        shown = "" if value is None else f" (got {value!r})"
        super().__init__(f"{parameter} must be {valid}{shown}")


class PlanningError(HugtotError, RuntimeError):
    """The planner could not produce a plan (the message says why)."""

    def __init__(self, code: int, message: str):
        self.code = code
        super().__init__(message)
