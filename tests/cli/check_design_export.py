#!/usr/bin/env python3
"""Reads a `design --export FILE.py` back with sympy and checks it against routes of its own:
  1. Q(t1, L1) at each integer L1 = c given is proportional over Q(sqrt d) to the slice's own Q of
     `cusps --L1 c --export SLICE_c.py` (the slice engine, which knows nothing of the family);
  2. every critical polynomial of kind discriminant or locus:* at L1 = c equals, exactly, the
     resultant in t1 that defines it, computed by sympy from the exported Q and loci at L1 = c
     (over Z[w], reduced modulo w^2 - d);
  3. with the design's JSON: each critical polynomial's number of positive real roots that are
     this platform's (a real root r of the norm a^2 - d b^2 is one of a + w b when |a + w b| is the
     smaller of a +- w b at r, narrowed to 1e-30) equals its `roots_in_range` (range (0, inf)).
Usage: check_design_export.py DESIGN.py DESIGN.json [c SLICE_c.py]... [--no-roots]  (--no-roots: not 3,
which takes sympy minutes on norms of degree several hundred). Prints the number of checks made."""
import json
import sys

from sympy import Poly, QQ, Rational, resultant, rem, sqrt, symbols


def load(path):
    ns = {}
    exec(open(path).read(), ns)
    return ns


def main():
    ns = load(sys.argv[1])
    doc = json.load(open(sys.argv[2]))
    d, parts, L1, t1 = ns["d"], ns["parts"], ns["L1"], ns["t1"]
    W = symbols("W")
    checks = 0

    def at(name, c):  # (a, b) at L1 = c, polynomials in t1
        a, b = parts[name]
        return Poly(a.subs(L1, c), t1, domain=QQ), Poly(b.subs(L1, c), t1, domain=QQ)

    def times(x, y):  # (a1 + w b1)(a2 + w b2)
        return (x[0] * y[0] + x[1] * y[1] * Poly(d, t1, domain=QQ), x[0] * y[1] + x[1] * y[0])

    pairs = [a for a in sys.argv[3:] if a != "--no-roots"]
    for k in range(0, len(pairs), 2):
        c = Rational(pairs[k])
        qd = at("Q", c)
        sl = load(pairs[k + 1])
        assert sl["d"] == d, "the slice's field differs from the family's"
        qs = tuple(Poly(e, sl["t1"], domain=QQ).as_expr().subs(sl["t1"], t1) for e in sl["parts"]["Q"])
        qs = (Poly(qs[0], t1, domain=QQ), Poly(qs[1], t1, domain=QQ))
        n = max(qd[0].degree(), qd[1].degree())
        if n == max(qs[0].degree(), qs[1].degree()):
            lc = lambda q: (Poly(q[0].coeff_monomial(t1 ** n), t1, domain=QQ),
                            Poly(q[1].coeff_monomial(t1 ** n), t1, domain=QQ))
            left, right = times(qd, lc(qs)), times(qs, lc(qd))
            assert (left[0] - right[0]).is_zero and (left[1] - right[1]).is_zero, "Q(t1, %s) is not the slice's Q" % c
        else:
            # The family keeps the square-free part of a Q with a repeated factor (a base similar
            # to the platform): the same roots, so the norms' square-free parts are proportional.
            nd = (times(qd, (qd[0], -qd[1]))[0]).sqf_part().monic()
            ns_ = (times(qs, (qs[0], -qs[1]))[0]).sqf_part().monic()
            assert (nd - ns_).is_zero, "Q(t1, %s) and the slice's Q have different roots" % c
        checks += 1
        # The resultants at L1 = c (the specialisation is the resultant when Q keeps its degree).
        f = qd[0].as_expr() + W * qd[1].as_expr()
        df = f.diff(t1)
        for p in doc_polys(parts):
            kind = p
            if not (kind == "critical_discriminant" or kind.startswith("critical_locus_")):
                continue
            if kind == "critical_discriminant":
                g = df
            else:
                name = kind[len("critical_"):]
                if name not in parts:
                    continue
                la, lb = at(name, c)
                g = la.as_expr() + W * lb.as_expr()
            r = Poly(rem(Poly(resultant(f, g, t1), W).as_expr(), W ** 2 - d, W), W)
            ca, cb = (e.subs(L1, c) for e in parts[kind])
            ra = r.coeff_monomial(1)
            rb = r.coeff_monomial(W) if d != 1 else 0
            if d == 1:
                assert ra + rb == ca + cb, "%s at L1 = %s is not its resultant" % (kind, c)
            else:
                assert ra == ca and rb == cb, "%s at L1 = %s is not its resultant" % (kind, c)
            checks += 1
    # 3. the roots of each critical polynomial, counted by sympy.
    listed = {p["kind"]: p for p in doc.get("critical_polynomials", [])} if "--no-roots" not in sys.argv else {}
    for p in listed.values():
        name = "critical_" + export_name(p["kind"])
        if name not in parts or p.get("part_degree", -1) >= 0:
            continue
        a, b = Poly(parts[name][0], L1, domain=QQ), Poly(parts[name][1], L1, domain=QQ)
        N = (a * a - Poly(d, L1, domain=QQ) * b * b).sqf_part()
        count = 0
        w = sqrt(d)
        for (lo, hi), _ in N.intervals(eps=Rational(1, 10 ** 30)):
            m = (Rational(lo) + Rational(hi)) / 2
            if m <= 0:
                continue
            am, bm = a.eval(m), b.eval(m)
            if b.is_zero or abs((am + w * bm).evalf(80)) < abs((am - w * bm).evalf(80)):
                count += 1
        assert count == p["roots_in_range"], "%s: sympy finds %d positive roots, the design %d" % (
            p["kind"], count, p["roots_in_range"])
        checks += 1
    print(checks)


def doc_polys(parts):
    return list(parts.keys())


def export_name(kind):
    out = ""
    for ch in kind:
        if ch.isalnum():
            out += ch
        elif out and out[-1] != "_":
            out += "_"
    return out.rstrip("_")


main()
