"""The URL query <-> explorer parameters, checked against each parameter's bounds.

``parse`` never raises: every value is either accepted (converted and within
bounds) or refused with a one-line reason, and the default is kept.
Values are only ever converted to numbers, booleans or one of a fixed set of
names: nothing from the browser is evaluated or used as a path.
"""

import math

import param

MAX_VALUE_LENGTH = 64


def _text(raw):
    if isinstance(raw, (list, tuple)):
        raw = raw[-1] if raw else ""
    if isinstance(raw, bytes):
        raw = raw.decode("utf-8", errors="replace")
    return str(raw).strip()


def convert(p, text):
    """Value of parameter ``p`` from ``text``; ValueError with a reason if refused."""
    if len(text) > MAX_VALUE_LENGTH:
        raise ValueError("value too long")
    if isinstance(p, param.Boolean):
        low = text.lower()
        if low in ("true", "1", "yes", "on"):
            return True
        if low in ("false", "0", "no", "off"):
            return False
        raise ValueError("not true/false")
    if isinstance(p, param.Selector):
        names = [o for o in p.objects]
        if text not in names:
            raise ValueError(f"not one of {', '.join(map(str, names))}")
        return text
    if isinstance(p, param.Integer):
        try:
            value = int(text)
        except ValueError:
            raise ValueError("not an integer") from None
    elif isinstance(p, param.Number):
        try:
            value = float(text)
        except ValueError:
            raise ValueError("not a number") from None
        if not math.isfinite(value):
            raise ValueError("not a finite number")
    else:
        raise ValueError("not settable from the URL")
    lo, hi = p.bounds or (None, None)
    if (lo is not None and value < lo) or (hi is not None and value > hi):
        raise ValueError(f"out of range [{lo}, {hi}]")
    return value


def parse(args, parameterized, names):
    """(updates, errors) for the query ``args`` (name -> str, bytes or list of them)."""
    updates, errors = {}, []
    for key, raw in args.items():
        if key not in names:
            errors.append(f"unknown URL parameter {str(key)[:40]!r} ignored")
            continue
        text = _text(raw)
        try:
            updates[key] = convert(parameterized.param[key], text)
        except ValueError as exc:
            errors.append(f"URL parameter {key}={text[:40]!r} refused ({exc}); using the default")
    return updates, errors


def encode(parameterized, names):
    """The query for the current values (round-trips through ``parse``)."""
    out = {}
    for key in names:
        value = getattr(parameterized, key)
        out[key] = ("true" if value else "false") if isinstance(value, bool) else (
            repr(value) if isinstance(value, float) else str(value))
    return out
