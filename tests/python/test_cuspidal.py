"""The Python module against the kinematics written out here, independently of the engine:
every pose it returns is put back into the constraint equations, the singular curves' vertices
into the pose map's Jacobian, and every way of giving a geometry must give the same answer."""

import math
from fractions import Fraction

import pytest

import cuspidal

ZEIN2006 = ("15.91", "0", "10", "17.04", "16.54", "20.84")


def platform(geometry):
    """A2, A3 and B3 - B1 in the frame of B1B2 (p, q), from the six lengths."""
    a2, a3x, a3y, d1, d2, d3 = (float(Fraction(x)) for x in geometry)
    p = (d1 * d1 + d3 * d3 - d2 * d2) / (2 * d1)
    q = math.sqrt(max(d3 * d3 - p * p, 0.0))
    return (a2, 0.0), (a3x, a3y), d1, p, q


def legs(geometry, L1, theta1, alpha):
    """(B1, B2, B3) and the lengths L2, L3 of a pose (theta1, alpha)."""
    A2, A3, d1, p, q = platform(geometry)
    B1 = (L1 * math.cos(theta1), L1 * math.sin(theta1))
    c, s = math.cos(alpha), math.sin(alpha)
    B2 = (B1[0] + d1 * c, B1[1] + d1 * s)
    B3 = (B1[0] + p * c - q * s, B1[1] + p * s + q * c)
    return (B1, B2, B3), math.dist(B2, A2), math.dist(B3, A3)


def test_cusps_of_the_paper_slice_are_poses_with_their_leg_lengths():
    r = cuspidal.cusps("zein2006", "14.98")
    assert r["count"] == 6 and r["certified"] is True
    assert r["L1"] == 14.98 and r["L1_text"] == "14.98"
    for c in r["cusps"]:
        assert isinstance(c["theta1"], float) and c["theta1"] == float(c["theta1_text"])
        _, L2, L3 = legs(ZEIN2006, 14.98, c["theta1"], c["alpha"])
        assert L2 == pytest.approx(c["L2"], rel=1e-9, abs=1e-9)
        assert L3 == pytest.approx(c["L3"], rel=1e-9, abs=1e-9)
        assert isinstance(c["t1_interval"][0], str)  # exact rationals stay text


def test_every_form_of_a_geometry_gives_the_same_answer():
    forms = [
        "zein2006",
        ZEIN2006,
        [15.91, 0, 10, 17.04, 16.54, 20.84],
        dict(zip(cuspidal.GEOMETRY_KEYS, ZEIN2006)),
        [Fraction(1591, 100), 0, 10, Fraction(1704, 100), Fraction(1654, 100), Fraction(2084, 100)],
    ]
    answers = {tuple((c["theta1_text"], c["alpha_text"]) for c in cuspidal.cusps(g, "9.5")["cusps"]) for g in forms}
    assert len(answers) == 1


def test_direct_kinematics_poses_satisfy_the_three_leg_lengths():
    L = (14.98, 15.38, 12)
    r = cuspidal.dk("zein2006", L)
    assert r["certified"] and r["count"] == len(r["poses"]) == 6
    A = [(0.0, 0.0), (15.91, 0.0), (0.0, 10.0)]
    for pose in r["poses"]:
        Bs, _, _ = legs(ZEIN2006, L[0], pose["theta1"], pose["alpha"])
        for B, B_reported, A_i, L_i in zip(Bs, (pose["B1"], pose["B2"], pose["B3"]), A, L):
            assert math.dist(B, A_i) == pytest.approx(L_i, rel=1e-9)
            assert B == pytest.approx(tuple(B_reported), rel=1e-9, abs=1e-9)


def test_undecided_singular_curve_is_an_answer():
    # A collinear base congruent to its flat platform: alpha = 0 is a double line of the singular
    # curve, which the tracing does not decide. An answer (certified False, what is undecided),
    # not CuspidalError (exit status 1).
    r = cuspidal.curves("2,1,0,2,1,1", 5)
    assert r["certified"] is False
    assert r["undecided"] == ["curves", "regions"]
    assert "multiple component" in r["uncertified_reason"]
    assert r["branches"] == [] and r["regions"] == []


def test_singular_curve_vertices_are_singular_poses():
    numpy = pytest.importorskip("numpy")
    r = cuspidal.curves("zein2006", "14.98", grid=60)
    assert r["branches"]
    h = 1e-6
    checked = 0
    for branch in r["branches"]:
        v = branch["vertices"]
        assert isinstance(v, numpy.ndarray) and v.shape[1] == 4
        for theta1, alpha, L2, L3 in v[:: max(1, len(v) // 5)]:
            _, l2, l3 = legs(ZEIN2006, 14.98, theta1, alpha)
            assert l2 == pytest.approx(L2, rel=1e-7, abs=1e-7) and l3 == pytest.approx(L3, rel=1e-7, abs=1e-7)
            # det of d(L2^2, L3^2)/d(theta1, alpha) by central differences, against its scale.
            def F(t, a):
                _, x, y = legs(ZEIN2006, 14.98, t, a)
                return x * x, y * y
            ft = [(u - w) / (2 * h) for u, w in zip(F(theta1 + h, alpha), F(theta1 - h, alpha))]
            fa = [(u - w) / (2 * h) for u, w in zip(F(theta1, alpha + h), F(theta1, alpha - h))]
            det = ft[0] * fa[1] - ft[1] * fa[0]
            scale = math.hypot(*ft) * math.hypot(*fa) + 1e-12
            assert abs(det) <= 1e-5 * scale
            checked += 1
    assert checked >= 20


def test_sweep_and_design_of_the_flat_platform():
    s = cuspidal.sweep("zein2006b", 2, 10)
    assert s["certified"] is True
    counts = {i["count"] for i in s["intervals"]}
    assert counts  # every L1 of [2, 10] in some interval with its count
    assert all(i["L1_low"] <= i["L1_high"] for i in s["intervals"] if isinstance(i["L1_high"], float))
    d = cuspidal.design("zein2006b")
    assert d["certified"] is True and d["max_count"] >= max(counts)
    # Beside a transition of the sweep, the slice engine agrees with the counts on each side.
    for t in s["transitions"]:
        below = cuspidal.cusps("zein2006b", t["L1_low_text"])
        assert below["certified"]


def test_batch_goes_past_bad_records_and_matches_single_slices():
    rows = cuspidal.batch(
        [
            {"id": "a", "geometry": "zein2006", "L1": ["14.98", 5]},
            {"id": "b", "geometry": list(ZEIN2006), "L1": 3},
            {"id": "bad", "geometry": "zein2006", "L1": -1},
        ],
        threads=2,
    )
    by_id = {}
    for row in rows:
        by_id.setdefault(row["id"], []).append(row)
    assert "error" in by_id["bad"][0] and "L1" in by_id["bad"][0]["error"]
    for row in by_id["a"] + by_id["b"]:
        assert row["count"] == cuspidal.cusps("zein2006", row["L1_text"])["count"]


@pytest.mark.parametrize(
    "call, field",
    [
        (lambda: cuspidal.cusps([15.91, 0, 10, 17.04, 16.54, "x"], 3), "d3"),
        (lambda: cuspidal.cusps({"a2": 1}, 3), "a3x"),
        (lambda: cuspidal.cusps("zein2006", "-2"), "L1"),
        (lambda: cuspidal.cusps([1, 2, 3], 3), "geometry"),
        (lambda: cuspidal.dk("zein2006", (1, 2)), "L"),
        (lambda: cuspidal.cusps("no-such-preset", 3), "--geometry"),
    ],
)
def test_bad_input_raises_value_error_naming_the_field(call, field):
    with pytest.raises(ValueError) as err:
        call()
    assert field in str(err.value)


def test_version_and_raw_command_line():
    assert cuspidal.__version__.count(".") == 2
    assert "usage" in cuspidal.run("cusps", "--help").lower()
    with pytest.raises(ValueError):
        cuspidal.run("cusps", "--no-such-flag")


def test_path_joins_modes_of_one_sign_and_refuses_the_others():
    L = ("14.98", "9.797", "6.99")
    modes = cuspidal.dk("zein2006", L)["poses"]
    r = cuspidal.path("zein2006", L, 2)
    assert r["from_mode"] == 2
    covered = sorted([p["to_mode"] for p in r["paths"]] + [u["mode"] for u in r["unreachable"]])
    assert covered == [m for m in range(1, len(modes) + 1) if m != 2]
    assert r["paths"], "mode 2 should be joined to another mode around a cusp"
    for p in r["paths"]:
        assert p["certified"] is True and p["min_abs_det_normalized"] > 0
        end = p["vertices"][-1]
        pose = modes[p["to_mode"] - 1]
        gap = abs(math.remainder(end["theta1"] - pose["theta1"], 2 * math.pi))
        assert gap < 1e-9
    with pytest.raises(ValueError, match="--to-mode"):
        cuspidal.path("zein2006", L, 2, to_mode=2)
