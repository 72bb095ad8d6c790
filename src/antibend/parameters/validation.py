"""The checks of a value given for a key: numbers, ranges, choices, names, arrays, seeds.

Each ``check_*`` returns the value checked (and coerced: a float, an int, a 1-D array) or
raises :class:`~antibend.parameters.errors.ParameterError` naming the key, the value and
what is allowed, with the closest choice to a typo.  The parameter sections check their
fields with :func:`check_parameter`; every library function checks its arguments with these
before computing anything.
"""

from __future__ import annotations

import difflib
import math
import numbers
import os
from typing import Any

import numpy as np

from antibend.parameters.errors import ParameterError

__all__ = [
    "check_array",
    "check_assignment",
    "check_choice",
    "check_flag",
    "check_integer",
    "check_name",
    "check_number",
    "check_parameter",
    "check_path",
    "check_positive",
    "check_seed",
    "check_type",
    "closest",
    "is_real",
    "range_text",
    "unknown_key",
]


def closest(name, candidates, cutoff: float) -> str | None:
    """The candidate closest to ``name`` (:func:`difflib.get_close_matches`), if any is close enough.

    Parameters
    ----------
    name : object
        The name given (compared as text).
    candidates : iterable
        The known names (compared as text).
    cutoff : float
        Least similarity ratio of a match, from 0 to 1 [-].

    Returns
    -------
    str or None
        The closest candidate, or None when none reaches ``cutoff``.
    """
    close = difflib.get_close_matches(str(name), [str(c) for c in candidates], n=1, cutoff=cutoff)
    return close[0] if close else None


def check_choice(key: str, value, choices):
    """``value`` if it is one of ``choices``; else ParameterError listing them, with the closest.

    Parameters
    ----------
    key : str
        Name of the argument (for the error message).
    value : object
        The value given.
    choices : sequence of str
        The allowed values.

    Returns
    -------
    object
        ``value``.
    """
    if value in choices:
        return value
    raise _not_one_of(key, value, choices, closest(value, choices, 0.4), str)


def _not_one_of(key: str, value, allowed, close: str | None, show) -> ParameterError:
    """The error for ``value`` not among ``allowed``, each written by ``show`` (and ``close`` suggested)."""
    hint = f"; did you mean {show(close)}?" if close else ""
    return ParameterError(key, value, f"must be one of {', '.join(map(show, allowed))}{hint}")


def check_positive(key: str, value, unit: str = "") -> float:
    """``value`` as a float if it is a finite number > 0; else ParameterError naming ``key`` (and ``unit``).

    Parameters
    ----------
    key : str
        Name of the argument (for the error message).
    value : object
        The value given.
    unit : str
        Unit, for the message (e.g. ``"m/s"``).

    Returns
    -------
    float
        The checked value.
    """
    return check_number(key, value, low=0.0, low_open=True, unit=unit)


def is_real(value) -> bool:
    """Whether ``value`` is a real number (numpy scalars included) that is not a bool.

    Parameters
    ----------
    value : object
        The value given.

    Returns
    -------
    bool
        True for an int, a float or a numpy real scalar; False for a bool, text, None, ….
    """
    return isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_))


def check_number(
    key: str,
    value,
    *,
    low: float | None = None,
    high: float | None = None,
    low_open: bool = False,
    high_open: bool = False,
    unit: str = "",
    allow_inf: bool = False,
) -> float:
    """``value`` as a float if it is a real number in the range; else ParameterError naming ``key``.

    Bools, text, None, nan and (unless ``allow_inf``) infinities are refused; numpy
    scalars are accepted.  ``low``/``high`` are inclusive unless ``low_open``/``high_open``.

    Parameters
    ----------
    key : str
        Name of the argument (for the error message).
    value : object
        The value given.
    low : float, optional
        Lower bound, in the unit of ``value``; None: unbounded below.
    high : float, optional
        Upper bound, in the unit of ``value``; None: unbounded above.
    low_open : bool
        Exclude ``low`` itself (``low < x``).
    high_open : bool
        Exclude ``high`` itself (``x < high``).
    unit : str
        Unit, for the message (e.g. ``"m/s"``).
    allow_inf : bool
        Accept infinities (``+inf`` even above ``high``).

    Returns
    -------
    float
        The checked value.
    """
    span = range_text(low, high, low_open, high_open, allow_inf) + (f" [{unit}]" if unit else "")
    if not is_real(value):
        raise ParameterError(key, value, f"must be a number, {span}")
    try:
        x = float(value)
    except (OverflowError, ValueError):
        raise ParameterError(key, value, f"must be {span}") from None
    if math.isnan(x) or (math.isinf(x) and not allow_inf):
        raise ParameterError(key, value, f"must be {span}")
    if low is not None and (x < low or (low_open and x == low)):
        raise ParameterError(key, value, f"must be {span}")
    if high is not None and (x > high or (high_open and x == high)) and not (allow_inf and math.isinf(x) and x > 0):
        raise ParameterError(key, value, f"must be {span}")
    return x


def check_integer(key: str, value, *, low: int | None = None, high: int | None = None) -> int:
    """``value`` as an int if it is a whole number (numpy integers accepted) in ``[low, high]``.

    A float with a whole value (e.g. ``3.0``) is accepted; bools are refused.

    Parameters
    ----------
    key : str
        Name of the argument (for the error message).
    value : object
        The value given.
    low : int, optional
        Least allowed value (inclusive); None: unbounded below.
    high : int, optional
        Greatest allowed value (inclusive); None: unbounded above.

    Returns
    -------
    int
        The checked value.
    """
    span = range_text(low, high, False, False, False, whole=True)
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        if is_real(value) and math.isfinite(float(value)) and float(value).is_integer():
            value = int(value)
        else:
            raise ParameterError(key, value, f"must be {span}")
    n = int(value)
    if (low is not None and n < low) or (high is not None and n > high):
        raise ParameterError(key, value, f"must be {span}")
    return n


def check_seed(key: str, value) -> int:
    """A seed for :func:`numpy.random.default_rng`: a whole number from 0 to 2**63 - 1.

    Parameters
    ----------
    key : str
        Name of the argument (for the error message).
    value : object
        The value given.

    Returns
    -------
    int
        The checked seed.
    """
    return check_integer(key, value, low=0, high=2**63 - 1)


def check_flag(key: str, value) -> bool:
    """A bool (numpy bools accepted); ParameterError for anything else (e.g. the text ``"no"``).

    Parameters
    ----------
    key : str
        Name of the argument (for the error message).
    value : object
        The value given.

    Returns
    -------
    bool
        The checked value.
    """
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    raise ParameterError(key, value, "must be True or False")


def range_text(low, high, low_open, high_open, allow_inf, whole: bool = False) -> str:
    """What a range allows, in words: ``"a finite number from 0 to 1"``, ``"a whole number >= 2"``.

    Parameters
    ----------
    low, high : float or None
        The bounds (None: unbounded on that side).
    low_open, high_open : bool
        Whether the bound itself is excluded.
    allow_inf : bool
        Whether ``inf`` is allowed too (``", or inf"``).
    whole : bool
        A range of whole numbers (bounds printed as integers).

    Returns
    -------
    str
        The range as text, for an error message or a parameter's ``allowed`` entry.
    """
    kind = "a whole number" if whole else "a finite number"
    if whole:
        low, high = (None if b is None else _Whole(b) for b in (low, high))
    if low is not None and high is not None:
        text = f"{kind} from {low:g} to {high:g}"
        if low_open or high_open:
            text = f"{kind} with {low:g} {'<' if low_open else '<='} x {'<' if high_open else '<='} {high:g}"
    elif low is not None:
        text = f"{kind} {'>' if low_open else '>='} {low:g}"
    elif high is not None:
        text = f"{kind} {'<' if high_open else '<='} {high:g}"
    else:
        text = kind
    return text + (", or inf" if allow_inf else "")


class _Whole(int):
    """An int that formats as itself under ``:g`` (2**63 - 1, not 9.22337e+18)."""

    def __format__(self, spec):
        return str(int(self))


def check_type(key: str, value, types, what: str):
    """``value`` if it is an instance of ``types``; else TypeError naming the argument and what it needs.

    Parameters
    ----------
    key : str
        Name of the argument (for the error message).
    value : object
        The value given.
    types : type or tuple of type
        The accepted types.
    what : str
        What the argument must be, e.g. ``"a Vehicle (antibend.reference_vehicle())"``.

    Returns
    -------
    object
        ``value``.
    """
    if not isinstance(value, types):
        raise TypeError(f"{key} must be {what}, not {type(value).__name__}")
    return value


def check_path(key: str, value):
    """``value`` if it is a file name (``str`` or ``os.PathLike``); else TypeError naming the argument.

    Parameters
    ----------
    key : str
        Name of the argument (for the error message).
    value : object
        The value given (bytes, lists and mappings are refused).

    Returns
    -------
    str or os.PathLike
        ``value``.
    """
    if isinstance(value, (bytes, bytearray)) or not isinstance(value, (str, os.PathLike)):
        raise TypeError(f"{key} must be a file name (str or os.PathLike), not {type(value).__name__}")
    return value


def check_array(key: str, values, *, low: float | None = None, high: float | None = None, min_size: int = 1):
    """``values`` as a 1-D float array of finite numbers in ``[low, high]``, at least ``min_size`` of them.

    Parameters
    ----------
    key : str
        Name of the argument (for the error message).
    values : array_like
        The values given (a scalar counts as one value).
    low : float, optional
        Least allowed value (inclusive), in the unit of ``values``; None: unbounded below.
    high : float, optional
        Greatest allowed value (inclusive), in the unit of ``values``; None: unbounded above.
    min_size : int
        Least number of values.

    Returns
    -------
    numpy.ndarray
        The checked values, 1-D, float.
    """
    if isinstance(values, (str, bytes, bytearray, dict)):
        raise ParameterError(key, _short(values), "must be a sequence of numbers, not text or a mapping")
    try:
        raw = np.atleast_1d(np.asarray(values))
    except (TypeError, ValueError, OverflowError):
        raise ParameterError(key, _short(values), "must be a sequence of numbers") from None
    if raw.dtype.kind == "c" or (raw.dtype == object and any(isinstance(v, complex) for v in raw.ravel())):
        # a complex value is not a frequency, a speed or a length: its imaginary part is not dropped
        raise ParameterError(key, _short(values), "must be real numbers (complex values are refused)")
    if raw.dtype.kind in "bUSO" and not (raw.dtype == object and _all_real(raw)):
        raise ParameterError(key, _short(values), "must be a sequence of numbers (not text, bools or objects)")
    try:
        arr = raw.astype(float)
    except (TypeError, ValueError, OverflowError):
        raise ParameterError(key, _short(values), "must be a sequence of numbers") from None
    if arr.ndim != 1:
        raise ParameterError(key, _short(values), "must be a flat sequence of numbers")
    if arr.size < min_size:
        raise ParameterError(key, _short(values), f"must hold at least {min_size} number{'s' * (min_size > 1)}")
    bad = ~np.isfinite(arr)
    if low is not None:
        bad |= arr < low
    if high is not None:
        bad |= arr > high
    if bad.any():
        raise ParameterError(key, float(arr[np.argmax(bad)]), f"every value must be {range_text(low, high, 0, 0, 0)}")
    return arr


def _all_real(raw: np.ndarray) -> bool:
    """Every entry of an object array is a real number (Python or numpy int or float; no bool)."""
    return all(
        isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, (bool, np.bool_))
        for v in raw.ravel()
    )


def _short(values) -> str:
    text = repr(values)
    return text if len(text) <= 60 else text[:57] + "..."


def check_name(key: str, value, names) -> str:
    """``value`` if it is one of ``names`` (text); else ParameterError with the closest name.

    Parameters
    ----------
    key : str
        Name of the argument (for the error message).
    value : object
        The value given.
    names : iterable of str
        The allowed names.

    Returns
    -------
    str
        The checked name.
    """
    names = list(names)
    if isinstance(value, str) and value in names:
        return value
    raise _not_one_of(key, value, names, closest(value, names, 0.4) if isinstance(value, str) else None, repr)


def unknown_key(key: str, candidates, option: str | None = None) -> ParameterError:
    """The error for a parameter key not in ``candidates``, suggesting the closest one.

    Parameters
    ----------
    key : str
        The key given.
    candidates : iterable of str
        The known keys.
    option : str, optional
        Flag that gave the key (named in the message instead of the key).

    Returns
    -------
    ParameterError
        The error, not raised: the caller raises it.
    """
    close = closest(key, candidates, 0.5)
    hint = f"did you mean {close}?" if close else f"known keys: {', '.join(sorted(candidates))}"
    return ParameterError(option or key, key if option else "(unknown key)", f"is not a parameter; {hint}")


def check_parameter(key: str, value: Any, meta) -> float | None:
    """``value`` checked against the range in the field metadata ``meta`` of parameter ``key``.

    Parameters
    ----------
    key : str
        Dotted key of the parameter, ``section.field`` (for the error message).
    value : object
        The value given, in the parameter's unit; None only for an optional parameter.
    meta : mapping
        The field metadata: ``unit``, ``check`` (the range as text), ``low``, ``high``,
        ``low_open``, ``inf`` and ``optional``.

    Returns
    -------
    float or None
        The checked value (None for an optional parameter left unset).
    """
    if value is None:
        if meta["optional"]:
            return None
        raise ParameterError(key, value, f"must be {meta['check']}")
    if not is_real(value):
        raise ParameterError(key, value, f"must be a number, {meta['check']} [{meta['unit']}]")
    try:
        return check_number(
            key, value, low=meta["low"], high=meta["high"], low_open=meta["low_open"], allow_inf=meta["inf"]
        )
    except ParameterError:
        raise ParameterError(key, value, f"must be {meta['check']} [{meta['unit']}]") from None


def check_assignment(option: str, text, names, form: str, *, name_key: bool = False) -> tuple[str, str]:
    """``KEY=SPEC`` split into the key, one of ``names``, and the text after ``=``.

    The one reader of the ``KEY=…`` options (``--set``, ``--grid``, ``--vary``, ``--dist``,
    ``--criterion``): each parses its ``SPEC`` itself.

    Parameters
    ----------
    option : str
        The argument or option named in an error.
    text : str
        The text given, e.g. ``"bars.length=4:9"``.
    names : collection of str
        The known keys (e.g. :func:`~antibend.parameters.parameter_keys`).
    form : str
        What the text must be, for the error of a text without ``=``.
    name_key : bool
        Name the unknown key itself in its error rather than ``option``.

    Returns
    -------
    tuple of str
        The key and the ``SPEC`` text, both stripped.

    Raises
    ------
    ParameterError
        No ``=`` in ``text``, or a key not in ``names`` (the closest suggested).
    """
    if "=" not in text:
        raise ParameterError(option, text, form)
    key, spec = (p.strip() for p in text.split("=", 1))
    if key not in names:
        raise unknown_key(key, names, None if name_key else option)
    return key, spec
