"""Re-export of the project's input-error type (it lives in the leaf module planner.errors)."""

from planner.errors import InputError

__all__ = ["InputError"]
