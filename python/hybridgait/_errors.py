"""The exceptions hybridgait raises on purpose: bad input (:class:`InvalidArgumentError`,
:class:`UnknownNameError`, the command line's exit status 2) and numerical outcomes that are not a
success (:class:`NumericalFailure`, exit status 3)."""

from __future__ import annotations

from typing import Any


class Error(Exception):
    """Base class of every exception hybridgait raises on purpose."""

    __str__ = BaseException.__str__  # KeyError would quote the message


class InvalidArgumentError(Error, ValueError):
    """Bad input: a malformed, NaN, infinite or out-of-range value, a wrong array shape or dtype, an
    invalid option. The message names the problem and the fix (the command line's exit status 2)."""


class UnknownNameError(InvalidArgumentError, KeyError):
    """An unknown model, state, parameter, output, event or method name; the message lists the
    known ones."""


class NumericalFailure(Error):
    """A numerical outcome that is not a success (the command line's exit status 3): the walker
    fell, no event before t_max, no cycle found, the branch was lost, the optimization failed.

    Attributes: ``status`` (e.g. ``"no_event_before_t_max"``, ``"max_iterations"``), ``message``
    (why), ``result`` (the result object with everything computed, or None).
    """

    def __init__(self, status: str, message: str, result: Any = None):
        super().__init__(f"{status}: {message}" if message else status)
        self.status = status
        self.message = message
        self.result = result
