"""Exceptions shared by graspq_core.

Every error a user can cause with bad input is a :class:`GraspqError` subclass whose message is one
line saying what was wrong; the CLI prints it and exits non-zero, the ROS nodes put it in the
response's ``message`` field.
"""


class GraspqError(Exception):
    """Base class of the errors graspq reports to its users."""


class InputError(GraspqError, ValueError):
    """Malformed or out-of-range input (shapes, NaN, unknown ids, bad files)."""


class UnknownNameError(InputError, KeyError):
    """An object, hand, model or executable name that is not known."""

    def __str__(self):  # KeyError would quote the message
        return str(self.args[0]) if self.args else ''
