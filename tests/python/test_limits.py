"""Joint limits in the Python module (docs/limits.md, docs/python.md): every spelling of ``limits=``
gives the same judgement, and that judgement is the cusps' lengths, recomputed here from the
pose and the six design numbers, against the ranges; bad limits raise naming the field."""

import math
from fractions import Fraction

import pytest

import cuspidal

ZEIN2006 = ("15.91", "0", "10", "17.04", "16.54", "20.84")


def lengths(geometry, L1, theta1, alpha):
    """L2 and L3 of the pose (theta1, alpha), from the six lengths (B3 - B1 = R(alpha) (p, q))."""
    a2, a3x, a3y, d1, d2, d3 = (float(Fraction(x)) for x in geometry)
    p = (d1 * d1 + d3 * d3 - d2 * d2) / (2 * d1)
    q = math.sqrt(max(d3 * d3 - p * p, 0.0))
    B1 = (L1 * math.cos(theta1), L1 * math.sin(theta1))
    c, s = math.cos(alpha), math.sin(alpha)
    B2 = (B1[0] + d1 * c, B1[1] + d1 * s)
    B3 = (B1[0] + p * c - q * s, B1[1] + p * s + q * c)
    return math.dist(B2, (a2, 0.0)), math.dist(B3, (a3x, a3y))


def expected(r, geometry, L1, ranges):
    """Each cusp inside the ranges {leg: (lo, hi)} by its recomputed lengths (far from the bounds)."""
    out = []
    for c in r["cusps"]:
        L = dict(zip(("L2", "L3"), lengths(geometry, L1, c["theta1"], c["alpha"])))
        inside = True
        for leg, (lo, hi) in ranges.items():
            if leg == "L1":
                continue
            assert min(abs(L[leg] - lo), abs(L[leg] - hi)) > 1e-6, "a bound too close for a float check"
            inside = inside and lo <= L[leg] <= hi
        out.append(inside)
    return out


@pytest.mark.parametrize("limits", [
    "L2=0..2",
    {"L2": ["0", "2"]},
    {"L2": (0, 2)},
    {"L2": [Fraction(0), 2.0]},
])
def test_every_spelling_of_limits_gives_the_judgement_of_the_recomputed_lengths(limits):
    r = cuspidal.cusps("zein2006", "14.98", limits=limits)
    want = expected(r, ZEIN2006, 14.98, {"L2": (0, 2)})
    assert [c["within_limits"] for c in r["cusps"]] == want
    assert r["count_within_limits"] == sum(want) == 1
    assert r["count"] == 6 and r["certified"] is True
    assert r["limits"]["L2"] == [0.0, 2.0]
    for c, inside in zip(r["cusps"], want):
        assert ("within_limits_reason" in c) == (not inside)


def test_one_range_for_the_three_legs_and_an_open_upper_bound():
    r = cuspidal.cusps("zein2006", "14.98", limits=("5", "30"))
    assert r["count_within_limits"] == sum(expected(r, ZEIN2006, 14.98, {"L2": (5, 30), "L3": (5, 30)}))
    r = cuspidal.cusps("zein2006", "14.98", limits={"L3": [20, None]})
    want = expected(r, ZEIN2006, 14.98, {"L3": (20, math.inf)})
    assert [c["within_limits"] for c in r["cusps"]] == want
    assert 0 < sum(want) < 6
    r = cuspidal.cusps("zein2006", "14.98", limits={"L3": [20, float("inf")]})
    assert [c["within_limits"] for c in r["cusps"]] == want


def test_without_limits_the_answer_has_no_limits_keys():
    r = cuspidal.cusps("zein2006", "14.98")
    assert "limits" not in r and "count_within_limits" not in r
    assert all("within_limits" not in c for c in r["cusps"])


def test_a_cusp_exactly_on_a_bound_is_inside_the_closed_range():
    # 15/2,0,10,3,5,4 at L1 = 14: the cusp at t1 = 1/7, alpha = pi has L2 = 49/10 exactly.
    g = ("15/2", "0", "10", "3", "5", "4")
    t1 = Fraction(1, 7)
    L2, L3 = lengths(g, 14, 2 * math.atan(t1), math.pi)
    assert L2 == pytest.approx(4.9, abs=1e-12) and L3 == pytest.approx(16.8, abs=1e-12)
    assert cuspidal.cusps(g, 14, limits={"L2": ["4.9", "5"]})["cusps"][0]["within_limits"] is True
    assert cuspidal.cusps(g, 14, limits={"L2": ["1", "4.9"]})["cusps"][0]["within_limits"] is True
    assert cuspidal.cusps(g, 14, limits={"L3": ["16.8", "16.8"]})["cusps"][0]["within_limits"] is True
    off = cuspidal.cusps(g, 14, limits={"L2": ["4.9000000000000000000000000001", "5"]})
    assert off["cusps"][0]["within_limits"] is False and off["certified"] is True


@pytest.mark.parametrize("limits, field", [
    ("30..5", "--limits"),
    ("-1..5", "--limits"),
    ("L2=1..5,L2=2..6", "--limits L2"),
    ("5-30", "--limits"),
    ({"L2": ["30", "5"]}, "--limits"),
    ({"L4": [1, 2]}, "limits"),
    ({}, "limits"),
    ({"L2": [1, 2, 3]}, "limits L2"),
])
def test_bad_limits_raise_value_error_naming_the_field(limits, field):
    with pytest.raises(ValueError) as err:
        cuspidal.cusps("zein2006", "14.98", limits=limits)
    assert field in str(err.value)


@pytest.mark.parametrize("limits", [5, {"L2": "0..2"}, {"L2": [True, 2]}, b"1..2"])
def test_limits_of_the_wrong_type_raise_type_error(limits):
    with pytest.raises(TypeError):
        cuspidal.cusps("zein2006", "14.98", limits=limits)


def test_an_L1_outside_its_range_is_refused_naming_L1():
    with pytest.raises(ValueError, match="--L1"):
        cuspidal.cusps("zein2006", "14.98", limits={"L1": ["15", "30"]})


def test_batch_records_with_limits():
    rows = cuspidal.batch([
        {"id": "in", "geometry": "zein2006", "L1": "14.98", "limits": {"L2": ["0", "2"]}},
        {"id": "bad", "geometry": "zein2006", "L1": "14.98", "limits": {"L2": ["30", "5"]}},
        {"id": "L1", "geometry": "zein2006", "L1": ["14.98", "3"], "limits": "L1=5..30"},
        {"id": "free", "geometry": "zein2006", "L1": "14.98"},
    ])
    by = {(r["id"], r.get("L1_text")): r for r in rows}
    one = by[("in", "14.98")]
    want = expected(one, ZEIN2006, 14.98, {"L2": (0, 2)})
    assert [c["within_limits"] for c in one["cusps"]] == want and one["count_within_limits"] == sum(want)
    assert "limits L2" in by[("bad", None)]["error"]
    assert by[("L1", "14.98")]["count_within_limits"] == 6
    assert "outside the joint limits" in by[("L1", "3")]["error"]
    assert "count_within_limits" not in by[("free", "14.98")]
    with pytest.raises(ValueError, match="records\\[0\\]: limits"):
        cuspidal.batch([{"geometry": "zein2006", "L1": "14.98", "limits": {"L9": [1, 2]}}])


def test_limits_reach_curves_and_path():
    r = cuspidal.curves("zein2006", "14.98", limits={"L2": [5, 30]})
    assert r["limits"]["L2_text"] == ["5", "30"]
    p = cuspidal.path("zein2006", ("14.98", "9.797", "6.99"), 2, limits="L2=5..30,L3=5..30")
    assert p["limits"]["L3_text"] == ["5", "30"]
    with pytest.raises(ValueError, match="--limits"):
        cuspidal.curves("zein2006", "14.98", limits="30..5")


# design(limits=...): the in-process answer is the command line's JSON, and its counts are those
# of the slices. 12,5,0,6,4,2 (a collinear base, a flat platform) has aligned cusps with legs
# |s1 L1 + s2 d1 - a2|, so its bounds are crossed at rational L1 (3, 5.5, 6.5, 9 for L2 in
# [0.5, 3]): a small, exact case (about 3 s per run).
COLLINEAR_FLAT = "12,5,0,6,4,2"
DESIGN_LIMITS = "L1=2..10,L2=0.5..3"


def _cli():
    """The cuspidal binary beside the module (CUSPIDAL_BIN under ctest; build/bin from build/python)."""
    import os
    import shutil
    from pathlib import Path
    candidates = [os.environ.get("CUSPIDAL_BIN"),
                  str(Path(cuspidal.__file__).resolve().parents[2] / "bin" / "cuspidal"),
                  shutil.which("cuspidal")]
    for c in candidates:
        if c and os.path.isfile(c) and os.access(c, os.X_OK):
            return c
    pytest.fail("no cuspidal binary to compare with (set CUSPIDAL_BIN)")


def _as_printed(obj):
    """The module's dict back in the command's JSON: a key with a *_text twin was the text."""
    if isinstance(obj, list):
        return [_as_printed(x) for x in obj]
    if not isinstance(obj, dict):
        return obj
    out = {}
    for key, value in obj.items():
        if key.endswith("_text") and key[:-5] in obj:
            continue
        out[key] = _as_printed(obj[key + "_text"] if key + "_text" in obj else value)
    return out


def _without_run_details(d):
    d = dict(d)
    d.pop("timings_ms")
    d.pop("threads")
    return d


def test_design_with_limits_is_the_command_lines_json_and_the_slices_counts():
    import json
    import subprocess
    d = cuspidal.design(COLLINEAR_FLAT, limits={"L1": ["2", "10"], "L2": ["0.5", 3]}, threads=2)
    cli = subprocess.run([_cli(), "design", "--geometry", COLLINEAR_FLAT, "--limits", DESIGN_LIMITS, "--json",
                          "--threads", "2", "--no-progress"], capture_output=True, text=True, check=True)
    printed = json.loads(cli.stdout)
    assert _without_run_details(_as_printed(d)) == _without_run_details(printed)
    assert d["limits"]["L2_text"] == ["0.5", "3"] and d["limits"]["L1_text"] == ["2", "10"]
    assert d["certified"] is True and d["from_text"] == "2" and d["to_text"] == "10"
    # Each interval's count within the limits is the slice's, at a rational L1 inside it (its
    # middle, away from the critical values at its ends).
    checked = 0
    for iv in d["intervals"]:
        lo, hi = Fraction(iv["L1_low_text"]), Fraction(iv["L1_high_text"])
        at = lo if lo == hi else (lo + hi) / 2
        s = cuspidal.cusps(COLLINEAR_FLAT, str(at), limits=DESIGN_LIMITS)
        assert s["count_within_limits"] == iv["count"], (str(at), iv)
        checked += 1
    assert checked >= 5
    assert [(w["L1_low_text"], w["L1_high_text"]) for w in d["cusps_within_limits"]] == [("3", "5.5"), ("6.5", "9")]


@pytest.mark.parametrize("limits", ["30..5", {"L2": ["3", "1"]}, "L2=1..2,L2=1..3", "L1=5..5", "-1..2"])
def test_design_bad_limits_raise_naming_limits_before_any_computation(limits):
    import time
    t0 = time.monotonic()
    with pytest.raises(ValueError, match="--limits"):
        cuspidal.design("zein2006", limits=limits)
    assert time.monotonic() - t0 < 5  # refused at the edge, not after classifying zein2006 (about 10 s)


def test_batch_design_records_are_design_and_keep_their_range():
    """A design record ("L1": "all") in Python: its range and limits reach the batch (a bad "from" is
    an error naming it), each interval's count is the slice engine's inside it, slices beside it."""
    geometry = "12,5,0,6,4,2"
    rows = cuspidal.batch([
        {"id": "all", "geometry": geometry, "L1": "all", "from": 2, "to": "10", "limits": {"L2": ["0.5", "3"]}},
        {"id": "inf", "geometry": geometry, "L1": "all", "from": Fraction(9, 2), "to": float("inf")},
        {"id": "bad", "geometry": geometry, "L1": "all", "from": "x"},
        {"id": "slice", "geometry": geometry, "L1": "4"},
    ])
    by = {r["id"]: r for r in rows}
    one = by["all"]["design"]
    assert one["from_text"] == "2" and one["to_text"] == "10" and one["limits"]["L2_text"] == ["0.5", "3"]
    assert by["all"]["certified"] is True and by["all"]["max_count"] == max(i["count"] for i in one["intervals"])
    # Each interval's count is the slice engine's within the limits at a point inside it.
    for iv in one["intervals"]:
        lo, hi = Fraction(iv["L1_low_text"]), Fraction(iv["L1_high_text"])
        x = lo if lo == hi else (lo + hi) / 2
        assert cuspidal.cusps(geometry, x, limits={"L2": ["0.5", "3"]})["count_within_limits"] == iv["count"]
    assert Fraction(by["inf"]["design"]["from_text"]) == Fraction(9, 2) and by["inf"]["design"]["to"] == math.inf
    assert "from" in by["bad"]["error"]
    assert by["slice"]["count"] == cuspidal.cusps(geometry, "4")["count"]


def test_family_rows_with_limits_count_inside_the_box():
    """family(limits=) rows: each row's design carries the limits, and its count in every interval is
    the slice engine's inside the box at a point of it (a member recomputed by cusps(limits=))."""
    rows = cuspidal.family("12,5,0,6,4,2", ("a2", 11, 13, 2), L1="2..10", limits={"L2": ["0.5", "3"]})
    assert [r["value"] for r in rows] == ["11", "13"]
    for r in rows:
        assert r["design"]["limits"]["L2_text"] == ["0.5", "3"]
        g = [r["geometry"][k] for k in ("a2", "a3x", "a3y", "d1", "d2", "d3")]
        for iv in r["design"]["intervals"][:4]:
            lo, hi = Fraction(iv["L1_low_text"]), Fraction(iv["L1_high_text"])
            x = lo if lo == hi else (lo + hi) / 2
            assert cuspidal.cusps(",".join(g), x, limits={"L2": ["0.5", "3"]})["count_within_limits"] == iv["count"]
    with pytest.raises(ValueError, match="--limits"):
        cuspidal.family("12,5,0,6,4,2", ("a2", 11, 13, 2), limits={"L2": ["3", "1"]})
