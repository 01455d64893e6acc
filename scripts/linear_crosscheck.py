#!/usr/bin/env python3
"""Closed-form and linear cross-checks quoted in the paper report (examples/paper/src/report.rs,
paper_values.rs `cross_checks`) and in the FMU READMEs. Standard library only:

    python3 scripts/linear_crosscheck.py

Inputs are the paper's numbers (Zhang et al. 2023, Sect. 2.1, Eqs. 15-21, Table 3) and the
committed barge heave RAO (fmus/barge_motion/resources/barge_rao.csv, scripts/capytaine/).
"Spectrum-weighted" means over the barge heave spectrum of the test sea: JONSWAP Hs 3 m,
Tp 12 s, gamma 3.3 (DNV-RP-C205 shape) times |heave RAO|^2, 0.001 rad/s steps up to 4 rad/s.

1. Eq. 21 low-pass H(s) = wn^2/(s + wn)^2, wn = 0.8 rad/s, at the spectral peaks Tp 8/12/16 s:
   gain |H| = wn^2/(wn^2 + w^2), phase delay 2*atan(w/wn)/w.
2. Compensation residual of the wreck heave (std ratio - 1) when the cylinder follows the
   lifter motion through C(s): residual |1 - C(iw)|, for C = a first-order lag 1/(1 + 0.6 s*s),
   a pure 0.6 s delay, and the Eq. 21 filter followed by the lag (SAHC without prediction on
   filtered input).
3. PHC against locked cylinders: the wreck as a mass on nine slings (k_s = 1.31 MN/m each), with
   the PHC gas spring k_gas = n*P0*(2A_p)^2/V0 in series with each sling; transmissibility
   |1/(1 - r^2 + 2i*zeta*r)|, r = w/wn, spectrum-weighted, for both wreck mass variants.

Output (this script, as committed):

    Eq. 21 filter: Tp  8 s gain 0.509 delay 1.98 s
        | Tp 12 s gain 0.700 delay 2.21 s
        | Tp 16 s gain 0.806 delay 2.32 s
    residual: first-order lag 0.6 s -71.1 %
        | pure delay 0.6 s -69.8 %
        | Eq. 21 + lag +10.9 %
    P0 = 11.22 MPa, k_gas = 2.619 MN/m
    PHC vs locked, variant 0 (2500 t x 1.5): zeta 1 % 1.090 -> 1.144 (+5.0 %)
        zeta 2 % 1.090 -> 1.144 (+4.9 %)
        zeta 5 % 1.089 -> 1.142 (+4.9 %)
    PHC vs locked, variant 1 (4660 t x 1.5): zeta 1 % 1.193 -> 1.415 (+18.6 %)
        zeta 2 % 1.189 -> 1.366 (+14.9 %)
        zeta 5 % 1.186 -> 1.332 (+12.3 %)
"""

import cmath
import csv
import math
from pathlib import Path

G = 9.81
RAO_CSV = Path(__file__).resolve().parent.parent / "fmus/barge_motion/resources/barge_rao.csv"


def heave_rao():
    rows = sorted(
        (float(r["omega_rad_s"]), float(r["heave_amp_m_per_m"]))
        for r in csv.DictReader(RAO_CSV.open())
    )

    def at(w):
        if w <= rows[0][0]:
            return 1.0  # long waves: the barge follows the surface
        if w >= rows[-1][0]:
            return 0.0
        for (w0, a0), (w1, a1) in zip(rows, rows[1:]):
            if w0 <= w <= w1:
                return a0 + (a1 - a0) * (w - w0) / (w1 - w0)
        return 0.0

    return at


def jonswap_shape(w, tp=12.0, gamma=3.3):
    wp = 2 * math.pi / tp
    s = 0.07 if w <= wp else 0.09
    return w**-5 * math.exp(-1.25 * (wp / w) ** 4) * gamma ** math.exp(-0.5 * ((w - wp) / (s * wp)) ** 2)


def main():
    wn, tau = 0.8, 0.6
    filt = lambda w: wn**2 / (1j * w + wn) ** 2
    parts = []
    for tp in (8, 12, 16):
        w = 2 * math.pi / tp
        parts.append(f"Tp {tp:2d} s gain {abs(filt(w)):.3f} delay {2 * math.atan(w / wn) / w:.2f} s")
    print("Eq. 21 filter: " + " | ".join(parts))

    rao = heave_rao()
    grid = [(i * 0.001, jonswap_shape(i * 0.001) * rao(i * 0.001) ** 2) for i in range(1, 4000)]
    total = sum(s for _, s in grid)

    def weighted(f):
        return math.sqrt(sum(f(w) ** 2 * s for w, s in grid) / total)

    lag = lambda w: 1 / (1 + 1j * w * tau)
    cases = [
        ("first-order lag 0.6 s", lag),
        ("pure delay 0.6 s", lambda w: cmath.exp(-1j * w * tau)),
        ("Eq. 21 + lag", lambda w: filt(w) * lag(w)),
    ]
    print("residual: " + " | ".join(f"{n} {(weighted(lambda w, c=c: abs(1 - c(w))) - 1) * 100:+.1f} %" for n, c in cases))

    f_top = 572e3 * G  # Sect. 2.1: 518 t at the claw + 54 t sling
    a_p, v0, n = 0.25, 1.5, 1.4  # Table 3
    p0 = f_top / (2 * a_p)  # Eq. 16 as a force balance
    k_gas = n * p0 * (2 * a_p) ** 2 / v0
    print(f"P0 = {p0 / 1e6:.2f} MPa, k_gas = {k_gas / 1e6:.3f} MN/m")

    k_s = 1.31e6
    k_series = k_s * k_gas / (k_s + k_gas)
    for name, m in (("variant 0 (2500 t x 1.5)", 1.5 * 2500e3), ("variant 1 (4660 t x 1.5)", 1.5 * 4660e3)):
        out = []
        for zeta in (0.01, 0.02, 0.05):
            def trans(k):
                w_n = math.sqrt(9 * k / m)
                return lambda w: abs(1 / (1 - (w / w_n) ** 2 + 2j * zeta * w / w_n))
            locked, phc = weighted(trans(k_s)), weighted(trans(k_series))
            out.append(f"zeta {zeta * 100:.0f} % {locked:.3f} -> {phc:.3f} ({(phc / locked - 1) * 100:+.1f} %)")
        print(f"PHC vs locked, {name}: " + "; ".join(out))


if __name__ == "__main__":
    main()
