"""cuspidal: certified cusp points and singular curves of planar 3-RPR parallel manipulators.

Every function runs the sub-command of the ``cuspidal`` command line of the same name in this
process and returns its JSON answer as Python objects, with the same keys (docs/python.md):

    >>> import cuspidal
    >>> r = cuspidal.cusps("zein2006", "14.98")
    >>> r["count"], r["certified"]
    (6, True)
    >>> r["cusps"][0]["L2"], r["cusps"][0]["L2_text"]
    (0.845282018280357, '0.845282018280357')

``geometry`` is a preset name ("zein2006", "zein2006b"), a sequence of the six numbers
a2, a3x, a3y, d1, d2, d3 (ints, exact strings such as "15.91" or "1591/100", Fractions, or
floats, read from their shortest decimal text), or a dict with those six keys. Lengths such as
L1 are taken the same way. Coordinates come back as floats, with the engine's exact decimal
text beside them under the key + "_text"; exact intervals stay strings. Bad input raises
ValueError (a bad value) or TypeError (a value of the wrong type) with a message that names the
field.

Ctrl-C stops a call within a fraction of a second and raises KeyboardInterrupt. ``timeout=S``
stops it after S seconds: the answer then says ``stopped_by_time: True``, ``certified: False``
and what is undecided (``sweep`` raises TimeoutError instead).
"""

import atexit
import decimal
import json
import math
import numbers
import os
import tempfile
from fractions import Fraction

from . import _cuspidal

__version__ = _cuspidal.__version__

# A command still stopping after a KeyboardInterrupt ends before the interpreter does.
atexit.register(_cuspidal.wait_idle, 30.0)
__all__ = ["cusps", "dk", "path", "curves", "sweep", "design", "family", "batch", "run", "CuspidalError"]

GEOMETRY_KEYS = ("a2", "a3x", "a3y", "d1", "d2", "d3")

# Keys whose string values are decimal coordinates or lengths: they also come as floats.
_NUMERIC_KEYS = {"theta1", "alpha", "L", "L1", "L2", "L3", "B1", "B2", "B3", "L1_low", "L1_high", "from", "to"}


class CuspidalError(RuntimeError):
    """The engine failed for a reason other than bad input (exit status 1, an internal error)."""


# The command line takes numbers of at most 100 digits (docs/architecture.md, input limits).
_MAX_INT = 10**100


def _text(value, field):
    """A text argument (a preset name, a route, a file name): a str without NUL characters."""
    if isinstance(value, os.PathLike):
        value = os.fspath(value)
    if not isinstance(value, str):
        raise TypeError(f"{field}: expected a str, got {type(value).__name__}")
    if "\0" in value:
        raise ValueError(f"{field}: contains a NUL character")
    return value


def _number_text(value, field):
    """An exact number's text for the command line (which checks its value and names the field)."""
    if isinstance(value, bool) or value is None:
        raise TypeError(f"{field}: expected a number, got {value!r}")
    if isinstance(value, str):
        return _text(value, field)
    if isinstance(value, numbers.Integral):
        value = int(value)
        if abs(value) >= _MAX_INT:
            raise ValueError(f"{field}: an integer of more than 100 digits (beyond the input limits)")
        return str(value)
    if isinstance(value, numbers.Rational):  # Fraction and the like
        num, den = int(value.numerator), int(value.denominator)
        if abs(num) >= _MAX_INT or den >= _MAX_INT:
            raise ValueError(f"{field}: a fraction of more than 100 digits (beyond the input limits)")
        return f"{num}/{den}"
    if isinstance(value, (numbers.Real, decimal.Decimal)):  # float, numpy floats, Decimal
        if isinstance(value, decimal.Decimal) and not value.is_finite() or \
                not isinstance(value, decimal.Decimal) and not math.isfinite(value):
            raise ValueError(f"{field}: expected a finite number, got {value!r}")
        return str(value)
    raise TypeError(f"{field}: expected a number (int, float, Fraction, Decimal or str), got {type(value).__name__}")


def _int_text(value, field):
    """An integer option (threads, digits, a mode): an int (not a bool) or its text."""
    if isinstance(value, bool) or not isinstance(value, (numbers.Integral, str)):
        raise TypeError(f"{field}: expected an integer, got {value!r}"[:200])
    return _text(value, field) if isinstance(value, str) else str(int(value))


def _switch(value, field):
    """A yes/no option: a bool (or NumPy's)."""
    if isinstance(value, bool) or type(value).__name__ == "bool_":
        return bool(value)
    raise TypeError(f"{field}: expected True or False, got {value!r}"[:200])


def _geometry_spec(geometry):
    """The --geometry argument for a preset name, six numbers or a dict with the six keys."""
    if isinstance(geometry, str):
        return _text(geometry, "geometry")
    if isinstance(geometry, (bytes, bytearray)):
        raise TypeError("geometry: expected a preset name (str), six numbers or a dict, got bytes")
    if isinstance(geometry, dict):
        missing = [k for k in GEOMETRY_KEYS if k not in geometry]
        if missing:
            raise ValueError(f"{missing[0]}: missing key in the geometry")
        values = [geometry[k] for k in GEOMETRY_KEYS]
    else:
        try:
            values = list(geometry)
        except TypeError:
            raise TypeError(f"geometry: expected a preset name, six numbers or a dict, got {type(geometry).__name__}") from None
        if len(values) != 6:
            raise ValueError(f"geometry: expected six numbers a2, a3x, a3y, d1, d2, d3, got {len(values)}")
    texts = [_number_text(v, k) for k, v in zip(GEOMETRY_KEYS, values)]
    for k, t in zip(GEOMETRY_KEYS, texts):
        if "," in t:
            raise ValueError(f"{k}: '{t}' is not a number")
    return ",".join(texts)


def _as_float(text):
    try:
        return float(Fraction(text)) if "/" in text else float(text)
    except (ValueError, ZeroDivisionError):
        return None


def _numbers(obj):
    """Floats beside the decimal strings of coordinate keys, recursively (the text is kept)."""
    if isinstance(obj, list):
        return [_numbers(x) for x in obj]
    if not isinstance(obj, dict):
        return obj
    out = {}
    for key, value in obj.items():
        value = _numbers(value)
        out[key] = value
        if key not in _NUMERIC_KEYS:
            continue
        if isinstance(value, str) and _as_float(value) is not None:
            out[key] = _as_float(value)
            out[key + "_text"] = value
        elif isinstance(value, list) and value and all(isinstance(v, str) for v in value):
            floats = [_as_float(v) for v in value]
            if all(f is not None for f in floats):
                out[key] = floats
                out[key + "_text"] = value
    return out


def run(*argv, timeout=None):
    """Runs ``cuspidal ARGV...`` in this process; returns its standard output (a str).

    Exit status 2 raises ValueError (bad input, the message names the field), 130 raises
    KeyboardInterrupt, any other failure CuspidalError. Ctrl-C stops the command within a
    fraction of a second (KeyboardInterrupt); ``timeout`` (seconds) stops it at that time and
    raises TimeoutError (the commands with a ``--timeout`` of their own answer instead).
    """
    args = []
    for i, a in enumerate(argv):
        a = os.fspath(a) if isinstance(a, os.PathLike) else a
        if isinstance(a, (bytes, bytearray)):
            raise TypeError(f"argument {i + 1}: expected a str, got bytes")
        a = str(a)
        if "\0" in a:
            raise ValueError(f"argument {i + 1} ({args[-1] if args else 'the command'}): contains a NUL character")
        args.append(a)
    seconds = 0.0
    if timeout is not None:
        if isinstance(timeout, bool) or not isinstance(timeout, numbers.Real) or not timeout >= 0:
            raise (TypeError if not isinstance(timeout, numbers.Real) or isinstance(timeout, bool) else ValueError)(
                f"timeout: expected a number of seconds >= 0, got {timeout!r}"[:200])
        seconds = float(timeout)
    status, out, err = _cuspidal.run(args, seconds)
    if status == 0:
        return out
    message = err.strip() or f"cuspidal {argv[0] if argv else ''}: exit status {status}"
    if status == 2:
        raise ValueError(message)
    if status == 130:
        raise KeyboardInterrupt(message)
    raise CuspidalError(message)


def _json(*argv):
    return _numbers(json.loads(run(*argv)))


# The options of each kind: integers, numbers, text, switches (a flag without a value).
_INT_OPTIONS = {"threads", "digits", "grid", "slices"}
_NUMBER_OPTIONS = {"timeout"}
_SWITCHES = {"at_events", "no_progress", "no_regions", "free_L1", "resume", "retry_timeouts"}


def _options(**flags):
    args = []
    for name, value in flags.items():
        if value is None:
            continue
        flag = "--" + name.replace("_", "-")
        if name in _SWITCHES:
            if _switch(value, name):
                args.append(flag)
        elif name in _INT_OPTIONS:
            args += [flag, _int_text(value, name)]
        elif name in _NUMBER_OPTIONS:
            args += [flag, _number_text(value, name)]
        else:
            args += [flag, _text(value, name)]
    return args


def _lengths(L):
    """The --L argument for a joint point (L1, L2, L3)."""
    if isinstance(L, (str, bytes, bytearray, dict)):
        raise TypeError(f"L: expected three leg lengths (L1, L2, L3), got {type(L).__name__}")
    try:
        L1, L2, L3 = L
    except (TypeError, ValueError):
        raise ValueError(f"L: expected three leg lengths (L1, L2, L3), got {L!r}"[:200]) from None
    return ",".join(_number_text(v, n) for v, n in zip((L1, L2, L3), ("L1", "L2", "L3")))


_LEGS = ("L1", "L2", "L3")


def _range(value, field):
    """(lower, upper) texts of one leg's range: a pair (upper "inf", float("inf") or None: no upper bound)."""
    if isinstance(value, (str, bytes, bytearray, dict)):
        raise TypeError(f"{field}: expected a range [lower, upper], got {type(value).__name__}")
    try:
        lo, hi = value
    except (TypeError, ValueError):
        raise ValueError(f"{field}: expected a range [lower, upper], got {value!r}"[:200]) from None
    if hi is None or (isinstance(hi, str) and hi.strip() == "inf") or \
            (isinstance(hi, float) and math.isinf(hi) and hi > 0):
        hi_text = "inf"
    else:
        hi_text = _number_text(hi, field)
    return _number_text(lo, field), hi_text


def _limits_text(limits, field="limits"):
    """The --limits argument of joint limits (docs/limits.md): a str as on the command line
    ("5..30", "L2=5..30,L3=0..inf"), a dict {"L2": ["5", "30"], ...} (a leg left out is free), or
    one pair (lower, upper) for the three legs."""
    if isinstance(limits, str):
        return _text(limits, field)
    if isinstance(limits, dict):
        if not limits:
            raise ValueError(f"{field}: no leg given (expected e.g. {{'L2': ['5', '30']}})")
        parts = []
        for leg, value in limits.items():
            if leg not in _LEGS:
                raise ValueError(f"{field}: unknown leg {leg!r} (expected L1, L2 or L3)"[:200])
            lo, hi = _range(value, f"{field} {leg}")
            parts.append(f"{leg}={lo}..{hi}")
        return ",".join(parts)
    if isinstance(limits, (list, tuple)):
        lo, hi = _range(limits, field)
        return f"{lo}..{hi}"
    raise TypeError(f"{field}: expected a str, a dict of ranges or one range, got {type(limits).__name__}")


def _limits_json(limits, field="limits"):
    """The same limits as the "limits" key of a batch record."""
    if isinstance(limits, str):
        return _text(limits, field)
    if isinstance(limits, dict):
        if not limits:
            raise ValueError(f"{field}: no leg given (expected e.g. {{'L2': ['5', '30']}})")
        out = {}
        for leg, value in limits.items():
            if leg not in _LEGS:
                raise ValueError(f"{field}: unknown leg {leg!r} (expected L1, L2 or L3)"[:200])
            out[leg] = list(_range(value, f"{field} {leg}"))
        return out
    if isinstance(limits, (list, tuple)):
        return list(_range(limits, field))
    raise TypeError(f"{field}: expected a str, a dict of ranges or one range, got {type(limits).__name__}")


def _limits_args(limits):
    return [] if limits is None else ["--limits", _limits_text(limits)]


def cusps(geometry, L1, digits=None, route=None, threads=None, timeout=None, limits=None):
    """The certified cusp points of the slice L1 = const (``cuspidal cusps --json``).

    ``limits``: joint limits (a str "5..30" or "L2=5..30,L3=0..inf", a dict {"L2": ["5", "30"]},
    or one pair for the three legs): the answer then has ``limits``, ``count_within_limits`` and
    each cusp's ``within_limits`` (docs/limits.md).
    """
    return _json("cusps", "--geometry", _geometry_spec(geometry), "--L1", _number_text(L1, "L1"), "--json",
                 *_limits_args(limits),
                 *_options(digits=digits, route=route, threads=threads, timeout=timeout, no_progress=True))


def dk(geometry, L, digits=None, timeout=None):
    """The certified direct kinematics at the joint point L = (L1, L2, L3) (``cuspidal dk``)."""
    return _json("dk", "--geometry", _geometry_spec(geometry), "--L", _lengths(L), "--json",
                 *_options(digits=digits, timeout=timeout))


def path(geometry, L, from_mode, to_mode=None, free_L1=False, plot=None, animate=None, grid=None, timeout=None,
         limits=None):
    """Certified non-singular paths from assembly mode ``from_mode`` of the joint point L
    (``cuspidal path --json``, docs/paths.md): ``paths`` (each with its ``vertices``),
    ``unreachable`` and, when stopped by Ctrl-C or ``timeout``, ``undecided``. Modes are
    numbered from 1 as the poses of ``dk``.
    """
    args = ["path", "--geometry", _geometry_spec(geometry), "--L", _lengths(L), "--from-mode",
            _int_text(from_mode, "from_mode"), "--json"]
    if to_mode is not None:
        args += ["--to-mode", _int_text(to_mode, "to_mode")]
    if plot is not None:
        args += ["--plot", _text(plot, "plot")]
    if animate is not None:
        args += ["--animate", _text(animate, "animate")]
    return _json(*args, *_limits_args(limits), *_options(free_L1=free_L1, grid=grid, timeout=timeout, no_progress=True))


def curves(geometry, L1, grid=None, regions=True, timeout=None, limits=None):
    """The singular curves of the slice L1 = const (``cuspidal curves``, its curves.json).

    Each branch's ``vertices`` is a NumPy array with the columns theta1, alpha, L2, L3 (when
    NumPy is installed; a list of rows otherwise).
    """
    no_regions = not _switch(regions, "regions")
    with tempfile.TemporaryDirectory(prefix="cuspidal-") as out:
        run("curves", "--geometry", _geometry_spec(geometry), "--L1", _number_text(L1, "L1"), "--out", out,
            "--format", "json", "--quiet", *_limits_args(limits),
            *_options(grid=grid, no_regions=no_regions, timeout=timeout, no_progress=True))
        with open(os.path.join(out, "curves.json"), encoding="utf-8") as f:
            result = _numbers(json.load(f))
    try:
        import numpy
    except ImportError:  # pragma: no cover - NumPy is a Debian package the tests install
        return result
    for branch in result.get("branches", []):
        branch["vertices"] = numpy.asarray(branch["vertices"], dtype=float).reshape(-1, 4)
    return result


def sweep(geometry, start, stop, method=None, slices=None, digits=None, at_events=False, threads=None, route=None,
          timeout=None):
    """The cusp count over L1 in [start, stop] (``cuspidal sweep --json``); stop may be "inf".

    ``timeout`` (seconds) stops it and raises TimeoutError (the sweep has no time limit of its own
    that would say what is undecided).
    """
    argv = ["sweep", "--geometry", _geometry_spec(geometry), "--from", _number_text(start, "start"), "--to",
            _number_text(stop, "stop"), "--json",
            *_options(method=method, slices=slices, digits=digits, at_events=at_events, threads=threads,
                      route=route, no_progress=True)]
    return _numbers(json.loads(run(*argv, timeout=timeout)))


def design(geometry, digits=None, at_events=False, threads=None, route=None, timeout=None, limits=None):
    """The exact classification of the design over every L1 > 0 (``cuspidal design --json``)."""
    return _json("design", "--geometry", _geometry_spec(geometry), "--json", *_limits_args(limits),
                 *_options(digits=digits, at_events=at_events, threads=threads, route=route, timeout=timeout,
                           no_progress=True))


_VARY_NAMES = ("a2", "a3x", "a3y", "d1", "d2", "d3", "scale")


def _vary_spec(vary):
    """The --vary argument: "NAME=FROM..TO:N" as it is, or a tuple (NAME, FROM, TO, N)."""
    if isinstance(vary, str):
        return _text(vary, "vary")
    try:
        name, start, stop, members = vary
    except (TypeError, ValueError):
        raise TypeError(f"vary: expected 'NAME=FROM..TO:N' or (NAME, FROM, TO, N), got {vary!r}"[:200]) from None
    name = _text(name, "vary")
    if name not in _VARY_NAMES:
        raise ValueError(f"vary: unknown parameter {name!r} (expected one of {', '.join(_VARY_NAMES)})")
    return f"{name}={_number_text(start, 'vary')}..{_number_text(stop, 'vary')}:{_int_text(members, 'vary')}"


def _watch_rows(path, total, progress, stop, failure):
    """Calls progress(done, total) from a helper thread as rows reach the output file (each row is
    one line, appended whole when done); keeps the callback's first exception in failure."""
    last = -1
    while not stop.wait(0.25):
        try:
            with open(path, encoding="utf-8") as f:
                done = sum(1 for line in f if line.endswith("\n"))
        except OSError:
            continue
        if done != last:
            last = done
            try:
                progress(min(done, total), total)
            except BaseException as exc:  # reported to the caller after the run
                failure.append(exc)
                return


def family(geometry, vary, output=None, resume=False, retry_timeouts=False, threads=None, L1=None, digits=None,
           route=None, timeout=None, plot=None, limits=None, progress=None):
    """One number of a design over exact values, each member classified over L1 (``cuspidal family``,
    docs/families.md): the rows, one dict per member by increasing value.

    ``vary`` is "NAME=FROM..TO:N" or a tuple (NAME, FROM, TO, N), NAME one of a2, a3x, a3y, d1, d2,
    d3 or scale. Each row has ``vary``, ``value`` (exact text), ``geometry``, and either ``error``
    (an invalid member) or ``special``, ``certified``, ``max_count``, ``counts`` and ``design`` (what
    ``design()`` returns for that member). ``output`` keeps the rows in that JSON Lines file
    (``resume=True`` continues it); ``L1`` is a range "FROM..TO" (default "0..inf"); ``timeout``
    is per row; ``plot`` writes the map; ``limits`` (as for ``cusps``) makes every row count the cusps
    inside the joint limits (docs/limits.md). ``progress(done, total)``, when given, is called as rows
    are done (from a helper thread while the family runs, a last time with the final count from the
    calling thread); an exception it raises is raised after the run.
    """
    with tempfile.TemporaryDirectory(prefix="cuspidal-") as tmp:
        dst = os.fspath(output) if output is not None else os.path.join(tmp, "rows.jsonl")
        argv = ["family", "--geometry", _geometry_spec(geometry), "--vary", _vary_spec(vary), "--output",
                _text(dst, "output"), "--json"]
        if plot is not None:
            argv += ["--plot", _text(plot, "plot")]
        if L1 is not None:
            argv += ["--L1", _text(L1, "L1")]
        argv += list(_limits_args(limits))
        options = _options(resume=resume, retry_timeouts=retry_timeouts, threads=threads, digits=digits, route=route,
                           timeout=timeout, no_progress=True)
        if progress is None:
            summary = json.loads(run(*argv, *options))
        else:
            if not callable(progress):
                raise TypeError(f"progress: expected a callable progress(done, total), got {type(progress).__name__}")
            import threading
            total = int(_vary_spec(vary).rsplit(":", 1)[1]) if ":" in _vary_spec(vary) else 1
            stop, failure = threading.Event(), []
            watcher = threading.Thread(target=_watch_rows, args=(dst, total, progress, stop, failure), daemon=True)
            watcher.start()
            try:
                summary = json.loads(run(*argv, *options))
            finally:
                stop.set()
                watcher.join()
            if failure:
                raise failure[0]
            progress(summary["rows"], summary["members"])
        wanted = {r["value"] for r in summary["row_summaries"]}
        name = summary["vary"]["name"]
        with open(dst, encoding="utf-8") as f:
            rows = [json.loads(l) for l in f if l.strip()]
    rows = [r for r in rows if r.get("vary") == name and r.get("value") in wanted]
    rows.sort(key=lambda r: Fraction(r["value"]))
    return [_numbers(r) for r in rows]


def _record_line(record, line):
    try:
        return _record_text(record, line)
    except TypeError as exc:
        raise TypeError(f"records[{line - 1}]: {exc}") from None


def _record_text(record, line):
    if not isinstance(record, dict):
        raise ValueError(f"records[{line - 1}]: expected a dict with a geometry and L1")
    rec = {"id": record.get("id", line)}
    geometry = record.get("geometry")
    if geometry is None and all(k in record for k in GEOMETRY_KEYS):
        geometry = {k: record[k] for k in GEOMETRY_KEYS}
    if geometry is None:
        raise ValueError(f"records[{line - 1}]: geometry: missing key (a preset, six numbers or a dict)")
    if isinstance(geometry, str) and "," not in geometry:
        rec["geometry"] = geometry
    else:
        for k, text in zip(GEOMETRY_KEYS, _geometry_spec(geometry).split(",")):
            rec[k] = text
    if "L1" not in record:
        raise ValueError(f"records[{line - 1}]: L1: missing key")
    L1 = record["L1"]
    if isinstance(L1, (list, tuple)):
        rec["L1"] = [_number_text(v, "L1") if not isinstance(v, dict) else v for v in L1]
    elif isinstance(L1, dict):
        rec["L1"] = L1
    else:
        rec["L1"] = _number_text(L1, "L1")
    # A design record's range (L1 "all"): "to" may be infinite.
    for key in ("from", "to"):
        if record.get(key) is not None:
            value = record[key]
            infinite = isinstance(value, float) and math.isinf(value) and value > 0
            rec[key] = "inf" if infinite else _number_text(value, key)
    if record.get("limits") is not None:
        try:
            rec["limits"] = _limits_json(record["limits"])
        except ValueError as exc:
            raise ValueError(f"records[{line - 1}]: {exc}") from None
    return json.dumps(rec)


def batch(records, threads=None, timeout=None, digits=None, route=None):
    """Many slices at once (``cuspidal batch``): a list with one dict per slice or bad record.

    Each record is a dict with ``geometry`` (or the six keys), ``L1`` (a value, a list, or a
    range {"from": A, "to": B, "slices": n}, or "all": a design record, whose one dict carries the
    classification over L1 of ``design`` under ``design``, beside ``max_count`` and ``certified``;
    docs/batch.md), an optional ``id`` and optional ``limits`` (as for
    ``cusps``: its results then have ``count_within_limits`` and each cusp's ``within_limits``).
    A bad record gives a dict with ``error`` naming the field; the others are computed in worker
    processes.
    """
    with tempfile.TemporaryDirectory(prefix="cuspidal-") as tmp:
        src, dst = os.path.join(tmp, "in.jsonl"), os.path.join(tmp, "out.jsonl")
        with open(src, "w", encoding="utf-8") as f:
            for line, record in enumerate(records, start=1):
                f.write(_record_line(record, line) + "\n")
        run("batch", "--input", src, "--output", dst, "--quiet",
            *_options(threads=threads, timeout=timeout, digits=digits, route=route))
        with open(dst, encoding="utf-8") as f:
            rows = [_numbers(json.loads(l)) for l in f if l.strip()]
    rows.sort(key=lambda r: (r.get("line", 0), Fraction(r["L1_text"]) if "L1_text" in r else 0))
    return rows
