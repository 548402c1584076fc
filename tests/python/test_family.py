"""cuspidal.family (docs/families.md): the rows of a small family against design() of each member."""
import pytest

import cuspidal


def _without_run_details(d):
    d = dict(d)
    d.pop("timings_ms")
    d.pop("threads")
    return d


def test_family_rows_are_design_of_each_member_and_an_invalid_member_is_an_error_row(tmp_path):
    out = tmp_path / "rows.jsonl"
    rows = cuspidal.family([12, 6, 8, 6, 5, 5], ("scale", 0, 1, 3), output=out, threads=2)
    assert [r["value"] for r in rows] == ["0", "0.5", "1"]
    assert rows[0]["error"].startswith("d1:") and "design" not in rows[0]
    for row in rows[1:]:
        g = row["geometry"]
        member = [g[k] for k in cuspidal.GEOMETRY_KEYS]
        # The platform scaled about B1: d1, d2, d3 times the value, exactly.
        assert member == ["12", "6", "8"] + (["3", "2.5", "2.5"] if row["value"] == "0.5" else ["6", "5", "5"])
        assert row["special"] == ["similar"]
        assert _without_run_details(row["design"]) == _without_run_details(cuspidal.design(member))
    # The output keeps the rows: resumed, nothing is computed again, the same rows come back.
    again = cuspidal.family([12, 6, 8, 6, 5, 5], "scale=0..1:3", output=out, resume=True)
    assert [r["value"] for r in again] == ["0", "0.5", "1"]
    assert [r.get("counts") for r in again] == [r.get("counts") for r in rows]


@pytest.mark.parametrize("vary", ["a3y=2..1:3", "b7=1..2:3", "a3y=1..2:0"])
def test_family_bad_vary_names_the_flag(vary):
    with pytest.raises(ValueError, match="--vary"):
        cuspidal.family("zein2006", vary)


def test_family_bad_tuple():
    with pytest.raises(ValueError, match="vary"):
        cuspidal.family("zein2006", ("b7", 1, 2, 3))
    with pytest.raises(TypeError, match="vary"):
        cuspidal.family("zein2006", 3)


def test_family_progress_is_called_as_rows_are_done_and_ends_at_the_total():
    calls = []
    rows = cuspidal.family([12, 6, 8, 6, 5, 5], ("a2", 11, 13, 5), threads=1, progress=lambda d, t: calls.append((d, t)))
    assert len(rows) == 5
    assert calls[-1] == (5, 5) and all(t == 5 for _, t in calls)
    assert [d for d, _ in calls] == sorted(d for d, _ in calls)  # never goes back
    with pytest.raises(TypeError, match="progress"):
        cuspidal.family([12, 6, 8, 6, 5, 5], ("a2", 11, 13, 2), progress=5)

    def fails(done, total):
        raise RuntimeError("from the callback")
    with pytest.raises(RuntimeError, match="from the callback"):
        cuspidal.family([12, 6, 8, 6, 5, 5], ("a2", 11, 13, 2), progress=fails)
