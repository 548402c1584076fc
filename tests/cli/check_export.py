#!/usr/bin/env python3
"""Reads a `cusps --export FILE.py` back with sympy and checks it independently of the engine:
prints the number of real roots of Q(t1) over Q(sqrt d) (this platform's: a real root r of the
norm N = a^2 - d b^2 is a root of a + w b, not of its conjugate a - w b, when |a + w b| is the
smaller of the two at the midpoint of r's isolating interval narrowed to 1e-30), and checks that N(Q) and every removed factor divide N(R)
exactly. Usage: check_export.py FILE.py [FILE.json]  (with the JSON: the same polynomials)."""
import json
import sys

from sympy import Poly, QQ, Rational, sqrt


def main():
    ns = {}
    exec(open(sys.argv[1]).read(), ns)
    d, parts, t1 = ns["d"], ns["parts"], ns["t1"]
    w = sqrt(d)

    def poly(e):
        return Poly(e, t1, domain=QQ)

    def norm(name):
        a, b = poly(parts[name][0]), poly(parts[name][1])
        return a * a - poly(d) * b * b, a, b

    NQ, a, b = norm("Q")
    count = 0
    if b.is_zero:
        count = a.sqf_part().count_roots()
    else:
        # Isolating intervals of the real roots of N (exact, sympy's own), narrowed to 1e-30:
        # at the midpoint one of a +- w b is tiny, the other is not.
        for (lo, hi), _ in NQ.sqf_part().intervals(eps=Rational(1, 10**30)):
            m = (Rational(lo) + Rational(hi)) / 2
            am, bm = a.eval(m), b.eval(m)
            if abs((am + w * bm).evalf(80)) < abs((am - w * bm).evalf(80)):
                count += 1
    NR, _, _ = norm("R")
    q, rem = NR.div(NQ)
    assert rem.is_zero, "N(Q) does not divide N(R)"
    for name in parts:
        if name.startswith("removed_"):
            f = poly(parts[name][0])
            _, rem = NR.div(f)
            assert rem.is_zero, name + " does not divide N(R)"
    if len(sys.argv) > 2:
        doc = json.load(open(sys.argv[2]))
        assert int(doc["d"]) == d
        for p in doc["polynomials"]:
            if p["variables"] != ["t1"]:
                continue
            ea = sum(int(tm["a"]) * t1 ** tm["exponents"][0] for tm in p["terms"])
            eb = sum(int(tm["b"]) * t1 ** tm["exponents"][0] for tm in p["terms"])
            pa, pb = parts[p["name"]]
            assert poly(ea - pa).is_zero and poly(eb - pb).is_zero, p["name"] + ": .json and .py differ"
    print(count)


main()
