"""Keyword arguments checked for their types and handed to the C++ module as typed values: numbers
as floats, counts as ints, ``set``/``init`` as (name, value) pairs, names as lists of strings,
paths and choices as strings. Ranges, names and choices are judged in C++ by the job layer, once,
with the command line's messages (``--rtol``, ``--set slope``); a NaN or an infinity goes through
as a float, so that the library refuses it with its own message."""

from __future__ import annotations

import numbers as _numbers
import os as _os
from typing import Any, Dict, Iterable, List, Mapping, Optional, Tuple, Union

from ._errors import InvalidArgumentError

def _number(flag: str, value: Any) -> float:
    """A real number as a float (NaN and infinities included: the library refuses them)."""
    if isinstance(value, bool) or not isinstance(value, _numbers.Real):
        raise InvalidArgumentError(
            f"invalid value {value!r} for {flag}: not a number; give a finite number such as 0.02")
    try:
        return float(value)
    except OverflowError:
        raise InvalidArgumentError(
            f"invalid value {value!r} for {flag}: out of the range of double; give a finite number")


def _integer(flag: str, value: Any) -> int:
    if isinstance(value, bool) or not isinstance(value, _numbers.Integral):
        raise InvalidArgumentError(
            f"invalid value {value!r} for {flag}: not an integer; give an integer such as 1")
    return int(value)  # beyond the C++ side's long: refused there with the flag's range


def _assignments(flag: str, values: Optional[Mapping[str, Any]]) -> List[Tuple[str, float]]:
    if values is None:
        return []
    if not isinstance(values, Mapping):
        raise InvalidArgumentError(
            f"{flag} must be a dict of name: value, e.g. {{'slope': 0.02}}; got {type(values).__name__}")
    out = []
    for name, value in values.items():
        if not isinstance(name, str):
            raise InvalidArgumentError(f"{flag}: names must be strings; got {name!r}")
        out.append((name, _number(f"{flag} {name}", value)))
    return out


def _names(flag: str, values: Union[None, str, Iterable[str]]) -> List[str]:
    if values is None:
        return []
    if isinstance(values, str):
        values = values.split(",")
    try:
        out = list(values)
    except TypeError:
        raise InvalidArgumentError(
            f"{flag} takes a list of names or a comma-separated string; got {values!r}") from None
    for v in out:
        if not isinstance(v, str):
            raise InvalidArgumentError(f"{flag} takes state or parameter names (strings); got {v!r}")
    return out


def _text(flag: str, value: Any) -> Optional[str]:
    if value is None:
        return None
    if not isinstance(value, (str, _os.PathLike)):
        raise InvalidArgumentError(f"{flag} must be a string; got {value!r}")
    return _os.fspath(value)


def _optional(convert, flag: str, value: Any):
    """convert(flag, value), or None if the value is not given."""
    return None if value is None else convert(flag, value)


def _bounds(bounds: Optional[Mapping[str, Any]]) -> List[Tuple[str, float, float]]:
    """optimize()'s bounds {name: (lo, hi)} as (name, lo, hi) triples."""
    if bounds is None:
        return []
    if not isinstance(bounds, Mapping):
        raise InvalidArgumentError("bounds must be a dict of name: (lo, hi)")
    out = []
    for name, pair in bounds.items():
        if not isinstance(name, str):
            raise InvalidArgumentError(f"bounds: names must be strings; got {name!r}")
        try:
            lo, hi = pair
        except (TypeError, ValueError):
            raise InvalidArgumentError(
                f"bounds of {name!r} must be a pair (lo, hi); got {pair!r}") from None
        out.append((name, _number(f"--bounds {name} (LO)", lo),
                    _number(f"--bounds {name} (HI)", hi)))
    return out


# ---------------------------------------------------------------------------------------------
# A job's keyword arguments through the job layer's field declarations
# (lib/jobs/include/hybridgait/jobs/job_fields.h, listed by the C++ module's job_fields()): each
# field's key is its keyword (with a trailing "_" where the key is a Python keyword: ``from_``,
# ``with_``), converted by the kind of value it declares. A new job field needs no edit here.

import keyword as _keyword  # noqa: E402

_CONVERT = {
    "integer": _integer,
    "real": _number,
    "choice": _text,
    "text": _text,
    "model": _text,
    "flag": lambda flag, value: bool(value),
    "names": _names,
    "assignments": _assignments,
    "bounds": lambda flag, value: _bounds(value),
}
_fields_cache: Dict[str, Dict[str, Tuple[str, str]]] = {}


def _python_name(key: str) -> str:
    return key + "_" if _keyword.iskeyword(key) else key


def _job_fields(kind: str) -> Dict[str, Tuple[str, str]]:
    """{keyword: (key, value kind)} of a job kind's Python fields, in --help order."""
    fields = _fields_cache.get(kind)
    if fields is None:
        from ._native import core

        fields = {_python_name(key): (key, value) for key, value in core.job_fields(kind)}
        _fields_cache[kind] = fields
    return fields


def _job_args(kind: str, call: str, given: Mapping[str, Any]) -> Dict[str, Any]:
    """The typed values of the keyword arguments ``given`` (None: not given) of call ``call`` to
    a job of ``kind``, by the fields' keys; an unknown keyword is a TypeError, as Python's own."""
    fields = _job_fields(kind)
    out: Dict[str, Any] = {}
    for name, value in given.items():
        field = fields.get(name)
        if field is None:
            known = ", ".join(k for k in fields if k != "model")
            raise TypeError(f"{call}() got an unexpected keyword argument '{name}'; known: {known}")
        if value is None:
            continue
        key, value_kind = field
        out[key] = _CONVERT[value_kind]("--" + key.replace("_", "-"), value)
    return out
