"""Benchmark: 10^6 directions through `Sky.eval` against the Rust bulk path on the same
directions (in the same process, `skylum._skylum._bench_bulk`) and against the same formulas
written in numpy.

    python crates/skylum-py/bench/bench_eval.py [--n 1000000] [--rounds 15] [--burst 5]

The directions are the sequence of crates/skylum/benches/bulk.rs (`directions_1e6`):
zenith = frac(0.618034 i) 90 deg, azimuth = frac(0.414214 i) 360 deg, so that criterion's figure
for the Rust side is for the same directions. Targets (issue 12): Python <= 2x the Rust bulk
path, >= 10x faster than numpy. The numpy versions are also an independent check of the values.

`Sky.eval` writes into result buffers recycled from results already dropped (src/pool.rs); the
"without the pool" figure empties that pool before each call (`_skylum._pool_clear`), so that
the call gets its memory from the allocator, as before the pool.

The machine's speed drifts (a shared virtual machine: the same numpy call takes 55 ms in one
minute and 80 in the next), so the variants are interleaved: each of `--rounds` rounds times a
burst of calls of each variant back to back (`--burst` of each skylum variant, two of numpy)
and keeps the best of each burst, and a ratio is taken within each round, of bursts run within
a fraction of a second of each other. The report gives the median over the rounds of each time
and of each ratio, with the quartiles of the numpy ratio.

The first call of each `Sky.eval` burst follows numpy's work of 50-80 ms on one core, with the
other core idle; on this machine that call is slower (the idle virtual CPU is slow to resume:
an eval after 60 ms of a busy loop takes 9.3 ms against 6.3 back to back, and no slower after
a 128 MB cache flush), and the report gives its median on a line of its own.
"""

import argparse
import os
import time
import warnings

# OpenBLAS's worker threads (numpy's, started at import) spin for a while after each call that
# wakes them, and on a machine of two cores they take one from the Rust path's two threads:
# `Sky.eval` measured up to 35 % slower beside them. The numpy formulas here are elementwise,
# one thread whatever this says, so one BLAS thread changes nothing on their side. Set the
# variable before running to measure with the threads instead.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402

import skylum  # noqa: E402
from skylum import _skylum  # noqa: E402

SUN_ZENITH, SUN_AZIMUTH = 50.0, 135.0

# Preetham, Shirley & Smits 1999, appendix A.2 (4-digit paper coefficients): A..E = slope T +
# intercept, for Y, x, y; zenith chromaticity matrices Mx, My (rows T^2, T, 1; columns
# theta_s^3, theta_s^2, theta_s, 1); zenith luminance by the review's eqs. (1)-(2).
PY = [(0.1787, -1.4630), (-0.3554, 0.4275), (-0.0227, 5.3251), (0.1206, -2.5771), (-0.0670, 0.3703)]
PX = [(-0.0193, -0.2592), (-0.0665, 0.0008), (-0.0004, 0.2125), (-0.0641, -0.8989), (-0.0033, 0.0452)]
PYC = [(-0.0167, -0.2608), (-0.0950, 0.0092), (-0.0079, 0.2102), (-0.0441, -1.6537), (-0.0109, 0.0529)]
MX = np.array([[0.00166, -0.00375, 0.00209, 0.0], [-0.02903, 0.06377, -0.03202, 0.00394],
               [0.11693, -0.21196, 0.06052, 0.25886]])
MY = np.array([[0.00275, -0.00610, 0.00317, 0.0], [-0.04214, 0.08970, -0.04153, 0.00516],
               [0.15346, -0.26756, 0.06670, 0.26688]])


def directions(n):
    i = np.arange(n, dtype=np.float64)
    return (i * 0.618034) % 1.0 * 90.0, (i * 0.414214) % 1.0 * 360.0


def angles(z_deg, a_deg):
    """cos theta and gamma (spherical law of cosines, clipped), numpy style."""
    th, ph = np.radians(z_deg), np.radians(a_deg)
    ts, ps = np.radians(SUN_ZENITH), np.radians(SUN_AZIMUTH)
    ct = np.cos(th)
    cg = np.clip(ct * np.cos(ts) + np.sin(th) * np.sin(ts) * np.cos(ph - ps), -1.0, 1.0)
    return ct, np.arccos(cg), cg


def perez(coef, ct, g, cg, cie_form=False):
    """Perez et al. 1993 / Zotti et al. 2007 eq. (4) (or the CIE 2003 form, eq. (5))."""
    a, b, c, d, e = coef
    with np.errstate(divide="ignore"):
        grad = 1.0 + a * np.exp(b / ct)
    off = np.exp(d * np.pi / 2) if cie_form else 0.0
    return grad * (1.0 + c * (np.exp(d * g) - off) + e * cg * cg)


def perez_scalar(coef, theta, gamma, cie_form=False):
    a, b, c, d, e = coef
    off = np.exp(d * np.pi / 2) if cie_form else 0.0
    grad = 1.0 + a * np.exp(b / np.cos(theta)) if np.cos(theta) > 0 else 1.0
    return grad * (1.0 + c * (np.exp(d * gamma) - off) + e * np.cos(gamma) ** 2)


def preetham_numpy(z_deg, a_deg, t=2.5):
    ts = np.radians(SUN_ZENITH)
    chi = (4 / 9 - t / 120) * (np.pi - 2 * ts)
    yz = ((4.0453 * t - 4.9710) * np.tan(chi) - 0.2155 * t + 2.4192) * 1000.0
    tv, sv = np.array([t * t, t, 1.0]), np.array([ts**3, ts**2, ts, 1.0])
    xz, ycz = tv @ MX @ sv, tv @ MY @ sv
    ct, g, cg = angles(z_deg, a_deg)
    out = []
    for table, zv in ((PY, 1.0), (PX, xz), (PYC, ycz)):
        coef = [s * t + i for s, i in table]
        out.append(zv * perez(coef, ct, g, cg) / perez_scalar(coef, 0.0, ts))
    rel, x, y = out
    return yz * rel, rel, x, y


def cie12_numpy(z_deg, a_deg, lz=5000.0):
    # ISO 15469:2004 type 12: a = -1, b = -0.32, c = 10, d = -3, e = 0.45.
    coef = (-1.0, -0.32, 10.0, -3.0, 0.45)
    ts = np.radians(SUN_ZENITH)
    ct, g, cg = angles(z_deg, a_deg)
    rel = perez(coef, ct, g, cg, cie_form=True) / perez_scalar(coef, 0.0, ts, cie_form=True)
    return lz * rel, rel


def timed(f):
    t0 = time.perf_counter()
    f()
    return time.perf_counter() - t0


def fresh(sky, z, a):
    _skylum._pool_clear()
    sky.eval(z, a)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=1_000_000)
    ap.add_argument("--rounds", type=int, default=15)
    ap.add_argument("--burst", type=int, default=5)
    args = ap.parse_args()
    z, a = directions(args.n)
    load = " / ".join(f"{v:.2f}" for v in os.getloadavg())
    print(
        f"{args.n} directions, sun ({SUN_ZENITH}, {SUN_AZIMUTH}) deg, medians of {args.rounds} interleaved rounds of bursts of {args.burst}; "
        f"load average {load} on {os.cpu_count()} cores; OPENBLAS_NUM_THREADS={os.environ['OPENBLAS_NUM_THREADS']}"
    )
    ok = True
    for name, spec, npf in (
        ("preetham_Yxy", "preetham:T=2.5", preetham_numpy),
        ("cie_type12", "cie:type=12,Lz=5000", cie12_numpy),
    ):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", skylum.SkylumWarning)
            sky = skylum.Sky(spec, sun_zenith=SUN_ZENITH, sun_azimuth=SUN_AZIMUTH)
            r = sky.eval(z, a)
        ref = npf(z, a)
        dev = max(float(np.nanmax(np.abs(got / want - 1))) for got, want in zip((r.luminance, r.relative, r.x, r.y), ref))
        del r
        variants = {
            "python": lambda: sky.eval(z, a),
            "fresh": lambda: fresh(sky, z, a),
            # One timed call of the Rust bulk path (the first of the two warms it).
            "rust": lambda: _skylum._bench_bulk(spec, SUN_ZENITH, SUN_AZIMUTH, z, a, 2)[1],
            "numpy": lambda: npf(z, a),
        }
        for f in variants.values():
            f()
        rounds, first_calls = [], []
        for _ in range(args.rounds):
            t = {}
            for key, f in variants.items():
                calls = 2 if key == "numpy" else args.burst
                times = [f() if key == "rust" else timed(f) for _ in range(calls)]
                if key == "python":
                    first_calls.append(times[0])
                t[key] = min(times)
            rounds.append(t)
        med = {key: float(np.median([t[key] for t in rounds])) for key in variants}
        vs_numpy = np.array([t["numpy"] / t["python"] for t in rounds])
        vs_rust = float(np.median([t["python"] / t["rust"] for t in rounds]))
        fresh_numpy = float(np.median([t["numpy"] / t["fresh"] for t in rounds]))
        q1, q2, q3 = (float(v) for v in np.percentile(vs_numpy, [25, 50, 75]))
        ok &= vs_rust <= 2.0 and q2 >= 10.0
        print(
            f"{name:13} python eval {med['python'] * 1e3:6.2f} ms   rust bulk {med['rust'] * 1e3:6.2f} ms   "
            f"numpy {med['numpy'] * 1e3:6.2f} ms   without the pool {med['fresh'] * 1e3:6.2f} ms"
        )
        print(
            f"{'':13} python / rust = {vs_rust:.2f} (target <= 2)   numpy / python = {q2:.1f} "
            f"(target >= 10; quartiles {q1:.1f}, {q3:.1f})   without the pool {fresh_numpy:.1f}"
        )
        print(
            f"{'':13} first call after numpy's work: {np.median(first_calls) * 1e3:.2f} ms, "
            f"numpy / that = {med['numpy'] / float(np.median(first_calls)):.1f}"
        )
        print(f"{'':13} max |skylum / numpy - 1| = {dev:.1e}")
    print("targets met" if ok else "TARGETS NOT MET")


if __name__ == "__main__":
    main()
