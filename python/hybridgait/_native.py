"""The C++ extension ``_hybridgait`` (python/src/hybridgait_module.cc), with the package's exception
types registered, so that the library's InvalidArgument, UnknownName and Error arrive as
:class:`InvalidArgumentError`, :class:`UnknownNameError` and :class:`Error`."""

from . import _hybridgait as core
from ._errors import Error, InvalidArgumentError, UnknownNameError

core._set_exception_types(Error, InvalidArgumentError, UnknownNameError)

# The command line's exit status of a numerical outcome, as the calls return it.
EXIT_NUMERICAL = 3
