#!/usr/bin/env python3
"""Cross-check `dynstab derivatives` against an independent numpy horseshoe lattice.

A flat, swept, tapered wing (AVL file written here, YDUPLICATE, uniform spacing) is solved by a
small vectorised numpy vortex lattice written from the textbook formulation (Katz & Plotkin
§12.3), in AVL's own axes (X aft, Y right, Z up): horseshoes on the quarter-chord lines, control
points at three quarters, trailing legs along +X. At alpha = 0 the induced velocities of a planar
lattice are normal to it, so lift is ρVΓ·Δy and the lift slope, roll damping and rolling moment
due to the rates follow linearly. Compared: CL_alpha, Cm_alpha, Cl_p, CL_q, Cm_q (1e-8 rel).

Usage: check_vlm.py PATH_TO_DYNSTAB. Exit status 1 on disagreement.
"""
import json
import pathlib
import subprocess
import sys
import tempfile

import numpy as np

NC, NS = 4, 10  # chordwise, spanwise per half
CR, CT, B, SWEEP_LE, XREF = 1.0, 0.5, 6.0, 0.6, 0.4  # root/tip chord, span, tip LE x offset, ref x


def avl_text():
    s = 0.5 * (CR + CT) * B
    cmean = s / B
    return f"""check wing
0.0
0 0 0
{s} {cmean} {B}
{XREF} 0 0
SURFACE
W
{NC} 0.0 {NS} 0.0
YDUPLICATE
0
SECTION
0 0 0 {CR} 0
SECTION
{SWEEP_LE} {B / 2} 0 {CT} 0
""", s, cmean


def lattice():
    """Panels of both halves in AVL axes: bound-leg ends A, B, control points P."""
    A, Bv, P = [], [], []
    ys = np.linspace(0.0, B / 2, NS + 1)
    xle = lambda y: SWEEP_LE * y / (B / 2)
    ch = lambda y: CR + (CT - CR) * y / (B / 2)
    for k in range(NS):
        y0, y1 = ys[k], ys[k + 1]
        ym = 0.5 * (y0 + y1)
        for i in range(NC):
            f0, f1 = i / NC, (i + 1) / NC
            fq, fc = f0 + 0.25 * (f1 - f0), f0 + 0.75 * (f1 - f0)
            a = np.array([xle(y0) + fq * ch(y0), y0, 0.0])
            b = np.array([xle(y1) + fq * ch(y1), y1, 0.0])
            p = np.array([xle(ym) + fc * ch(ym), ym, 0.0])
            A.append(a); Bv.append(b); P.append(p)
    A, Bv, P = map(np.array, (A, Bv, P))
    mirror = np.array([1.0, -1.0, 1.0])
    # Left half: mirrored points, leg order reversed so the bound leg still runs in +Y
    # (then symmetric lift has equal circulations on both sides).
    return (np.vstack([A, Bv * mirror]), np.vstack([Bv, A * mirror]), np.vstack([P, P * mirror]))


def seg(p, a, b):
    r1 = p[:, None, :] - a[None, :, :]
    r2 = p[:, None, :] - b[None, :, :]
    c = np.cross(r1, r2)
    l1 = np.linalg.norm(r1, axis=2)
    l2 = np.linalg.norm(r2, axis=2)
    d = np.einsum("ijk,ijk->ij", r1, r2)
    return c * ((l1 + l2) / (4 * np.pi * l1 * l2 * (l1 * l2 + d)))[:, :, None]


def semi(p, a, e):
    r = p[:, None, :] - a[None, :, :]
    l = np.linalg.norm(r, axis=2)
    return np.cross(e, r) / (4 * np.pi * l * (l - r @ e))[:, :, None]


def main():
    binary = sys.argv[1]
    text, s, cmean = avl_text()
    with tempfile.TemporaryDirectory() as d:
        path = pathlib.Path(d) / "w.avl"
        path.write_text(text)
        out = subprocess.run([binary, "derivatives", str(path), "--json"], capture_output=True, text=True)
    if out.returncode != 0:
        raise SystemExit(f"dynstab failed: {out.stderr}")
    got = json.loads(out.stdout)["body_axes"]

    A, Bv, P = lattice()
    ex = np.array([1.0, 0.0, 0.0])  # trailing legs run aft (+X in AVL axes)
    V = seg(P, A, Bv) + semi(P, Bv, ex) - semi(P, A, ex)
    w = V[:, :, 2]  # normal (Z, up) wash of unit horseshoes
    dy = Bv[:, 1] - A[:, 1]
    xm = 0.5 * (A[:, 0] + Bv[:, 0])
    ym = 0.5 * (A[:, 1] + Bv[:, 1])
    q = 0.5  # rho = V = 1
    # Per unit alpha: free stream (1, 0, alpha) in AVL axes gives normal velocity alpha.
    g_a = np.linalg.solve(w, -np.ones(len(P)))
    # Pitch rate (nose up = rotation about +Y, in AVL axes as in body axes: the axes differ by
    # a proper rotation about Y): a point at X aft of the reference moves down by q·(X − Xref),
    # the air comes up at it: normal velocity +q (X − Xref).
    g_q = np.linalg.solve(w, -(P[:, 0] - XREF))
    # Roll rate (right wing down = rotation about −X in AVL axes): the point at Y moves down by
    # p·Y, the air comes up: normal velocity +p Y.
    g_p = np.linalg.solve(w, -P[:, 1])
    lift = lambda g: np.sum(g * dy)  # ρ V Γ Δy, up
    pitch = lambda g: -np.sum(g * dy * (xm - XREF))  # nose up: lift ahead of the ref point
    roll = lambda g: -np.sum(g * dy * ym)  # right wing down positive: lift at +Y rolls left
    ref = {
        "CL_alpha": lift(g_a) / (q * s),
        "Cm_alpha": pitch(g_a) / (q * s * cmean),
        "CL_q": lift(g_q) / (q * s) * 2 / cmean,
        "Cm_q": pitch(g_q) / (q * s * cmean) * 2 / cmean,
        "Cl_p": roll(g_p) / (q * s * B) * 2 / B,
    }
    bad = 0
    for k, v in ref.items():
        r = abs(got[k] - v) / abs(v)
        status = "ok" if r < 1e-8 else "MISMATCH"
        bad += status != "ok"
        print(f"{k:9s} dynstab {got[k]: .10f}  numpy {v: .10f}  rel {r:.1e}  {status}")
    if bad:
        return 1
    print("check_vlm: passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
