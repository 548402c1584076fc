"""Stopping the module's calls: Ctrl-C (SIGINT) raises KeyboardInterrupt within a second in every
function, with threads=2 where there are threads, and the module works on afterwards; timeout=
answers with stopped_by_time (sweep: TimeoutError); bad arguments raise ValueError or TypeError
naming the parameter, before anything runs.

The calls run in a child interpreter that is sent SIGINT while a call is under way (each call
runs for many seconds here, or, for dk, again and again); the child stamps the moment its
KeyboardInterrupt arrives with the same monotonic clock."""

import os
import signal
import subprocess
import sys
import textwrap
import time

import pytest

import cuspidal

CHILD = textwrap.dedent(
    r"""
    import sys, time, cuspidal
    out = sys.argv[2]
    calls = {
        "cusps": lambda: cuspidal.cusps("zein2006", "1e12", threads=2),
        "path": lambda: cuspidal.path("zein2006", ("1e12", "1e12", "1e12"), 1),
        "design": lambda: cuspidal.design("zein2006", threads=2),
        "sweep": lambda: cuspidal.sweep("zein2006", 1, 100, threads=2),
        "batch": lambda: cuspidal.batch([{"geometry": "zein2006", "L1": {"from": 1, "to": 40, "slices": 400}}],
                                        threads=2),
        "dk": lambda: cuspidal.dk("zein2006", ("14.98", "17.106", "18.792"), digits=1000),
        # the figures of curves (large PNGs) are its long part; the module's curves() writes none
        "curves": lambda: cuspidal.run("curves", "--geometry", "zein2006", "--L1", "14.98", "--out", out, "--size",
                                       "4000x4000", "--format", "png,json", "--grid", "2000", "--quiet"),
        "curves-regions": lambda: cuspidal.curves("zein2006", "14.98", grid=2000),
    }
    call = calls[sys.argv[1]]
    print("ready", flush=True)
    t0 = time.monotonic()
    calls_done = 0
    try:
        while time.monotonic() - t0 < 120:
            call()
            calls_done += 1
        print("finished", flush=True)
    except KeyboardInterrupt:
        print("interrupted %.6f %d" % (time.monotonic(), calls_done), flush=True)
    # the module goes on working
    print("after %d" % cuspidal.cusps("zein2006", "14.98")["count"], flush=True)
    """
)

# name, seconds before the signal (the long calls take several seconds each)
LONG = [("cusps", 1.0), ("path", 1.0), ("design", 1.0), ("sweep", 1.0), ("batch", 1.0), ("curves", 1.0),
        ("dk", 1.0), ("curves-regions", 0.2)]


def _cairo(tmp_path):
    try:
        cuspidal.run("curves", "--geometry", "zein2006", "--L1", "14.98", "--out", str(tmp_path / "probe"), "--format",
                     "png", "--size", "200x200", "--space", "pose", "--no-regions", "--quiet")
        return True
    except ValueError:
        return False


@pytest.mark.parametrize("name, delay", LONG)
def test_ctrl_c_raises_keyboard_interrupt_within_a_second(tmp_path, name, delay):
    if name == "curves" and not _cairo(tmp_path):
        pytest.skip("no Cairo: the PNG figures that make curves long are not available")
    script = tmp_path / "child.py"
    script.write_text(CHILD)
    child = subprocess.Popen([sys.executable, str(script), name, str(tmp_path / "out")], stdout=subprocess.PIPE,
                             text=True, env=dict(os.environ))
    try:
        assert child.stdout.readline().strip() == "ready"
        time.sleep(delay)
        assert child.poll() is None, "the child ended before the signal"
        sent = time.monotonic()
        child.send_signal(signal.SIGINT)
        line = child.stdout.readline().split()
        assert line and line[0] == "interrupted", "no KeyboardInterrupt: %r" % line
        latency = float(line[1]) - sent
        print("%s: KeyboardInterrupt %.3f s after SIGINT" % (name, latency))
        assert latency < 1.0, "%s: KeyboardInterrupt %.3f s after SIGINT" % (name, latency)
        if name not in ("dk", "curves-regions"):
            assert line[2] == "0", "the long call had finished before the signal"
        assert child.stdout.readline().strip() == "after 6"
        assert child.wait(timeout=60) == 0
    finally:
        if child.poll() is None:
            child.kill()
            child.wait()


def test_timeout_answers_what_is_undecided():
    t0 = time.monotonic()
    r = cuspidal.cusps("zein2006", "1e12", timeout=1, threads=2)
    assert r["stopped_by_time"] is True and r["interrupted"] is False and r["certified"] is False
    assert r["count"] is None and r["cusps"] == [] and "time limit" in r["uncertified_reason"]
    p = cuspidal.path("zein2006", ("1e12", "1e12", "1e12"), 1, timeout=1)
    assert p["stopped_by_time"] is True and p["certified"] is False and p["paths"] == []
    assert sorted(u["mode"] for u in p["undecided"]) == [2, 3, 4]
    d = cuspidal.design("zein2006", timeout=1, threads=2)
    assert d["stopped_by_time"] is True and d["certified"] is False and d["undecided"]
    c = cuspidal.curves("zein2006", "14.98", timeout=0.001)
    assert c["stopped_by_time"] is True and c["certified"] is False and c["branches"] == []
    assert c["undecided"] == ["curves", "cusps", "regions"]
    with pytest.raises(TimeoutError, match="sweep"):
        cuspidal.sweep("zein2006", 1, 100, timeout=1)
    assert time.monotonic() - t0 < 4 * 3  # each within 3 s of its start
    # without a stop the same calls answer in full
    assert cuspidal.cusps("zein2006", "14.98", timeout=60)["count"] == 6


BIG = 10**5000


@pytest.mark.parametrize(
    "call, field",
    [
        (lambda: cuspidal.cusps("zein2006", b"14.98"), "L1"),
        (lambda: cuspidal.cusps("zein2006", BIG), "L1"),
        (lambda: cuspidal.cusps("zein2006", object()), "L1"),
        (lambda: cuspidal.cusps("zein2006", "14.98\0"), "L1"),
        (lambda: cuspidal.cusps("zein2006", True), "L1"),
        (lambda: cuspidal.cusps("zein2006", float("nan")), "L1"),
        (lambda: cuspidal.cusps("zein2006", "14.98", threads=True), "threads"),
        (lambda: cuspidal.cusps("zein2006", "14.98", threads=2.0), "threads"),
        (lambda: cuspidal.cusps("zein2006", "14.98", digits=b"3"), "digits"),
        (lambda: cuspidal.cusps("zein2006", "14.98", route="paper\0"), "route"),
        (lambda: cuspidal.cusps("zein2006", "14.98", timeout=True), "timeout"),
        (lambda: cuspidal.cusps(b"zein2006", 3), "geometry"),
        (lambda: cuspidal.cusps("zein\x002006", 3), "geometry"),
        (lambda: cuspidal.cusps(object(), 3), "geometry"),
        (lambda: cuspidal.cusps([15.91, 0, 10, 17.04, 16.54, b"20.84"], 3), "d3"),
        (lambda: cuspidal.cusps([15.91, 0, 10, 17.04, BIG, 20.84], 3), "d2"),
        (lambda: cuspidal.dk("zein2006", ("14.98", object(), 12)), "L2"),
        (lambda: cuspidal.dk("zein2006", "14.98,15.38,12"), "L"),
        (lambda: cuspidal.path("zein2006", (14.98, 9.797, 6.99), True), "from_mode"),
        (lambda: cuspidal.path("zein2006", (14.98, 9.797, 6.99), 1, plot=b"x.svg"), "plot"),
        (lambda: cuspidal.curves("zein2006", 14.98, regions="no"), "regions"),
        (lambda: cuspidal.sweep("zein2006", 1, BIG), "stop"),
        (lambda: cuspidal.design("zein2006", threads=True), "threads"),
        (lambda: cuspidal.design("zein2006", at_events="yes"), "at_events"),
        (lambda: cuspidal.batch([{"geometry": "zein2006", "L1": b"3"}], threads=True), "L1"),
        (lambda: cuspidal.batch([{"geometry": "zein2006", "L1": 3}], threads=True), "threads"),
        (lambda: cuspidal.run("cusps", "--geometry", "zein\x002006", "--L1", "3"), "--geometry"),
        (lambda: cuspidal.run("cusps", b"--json"), "argument 2"),
    ],
)
def test_bad_arguments_name_the_parameter(call, field):
    with pytest.raises((ValueError, TypeError)) as err:
        call()
    assert field in str(err.value)
    assert len(str(err.value)) < 300
