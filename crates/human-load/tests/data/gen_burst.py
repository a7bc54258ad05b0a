#!/usr/bin/env python3
"""Reference values for the ISO 8041-1 burst test (tests/burst.rs), independent of the crate.

Test signal (ISO 8041-1:2017 clause 5.9, Table 6 and Figure 3, as transcribed in phonometry,
https://github.com/jmrplens/phonometry, src/phonometry/vibration/human/signal_burst.py):
a saw-tooth of amplitude 1 m/s² at 100 rad/s (f = 15.915 Hz). Each burst starts at an upward
zero crossing, x = 2·frac(u + ½) − 1 with u = f (t − t_start), and lasts a whole number n of
cycles (rises to +1, falls vertically to −1, rises back to 0). Bursts start at 1 s and repeat
every 10 s in a 60 s record (6 bursts); the "continuous" row runs from t = 0 to the end. The
weighting starts from rest. Quantities over the 60 s: r.m.s., VDV = (∫ a_w⁴ dt)^¼, MTVV = max of
the running r.m.s. with τ = 1 s, linear (window taken as zero before the record) and exponential.

The weighting is the analog ISO 2631-1 Annex A transfer function, built here from the standard's
parameters (not from the crate). Two independent evaluations:
1. reference (written): the exact analog response. The saw-tooth is a sum of ramps (slope 2f
   from each burst start, −2f from each burst end) and steps (−2 at every fall), so the output is
   a sum of the ramp and step responses, each a sum of the filter's modes by partial fractions
   (all poles simple; H(s)/s² is strictly proper because of the high pass's s²). The output is
   evaluated exactly on a 100 kHz grid; it is C² (relative degree ≥ 3), so the rectangle-rule
   integrals on that grid are exact to far below the 4th digit.
2. check (in the header): scipy's bilinear transform of the same transfer function at 200 kHz
   on the point-sampled saw-tooth; its largest relative difference to 1 is printed.

Run: python3 gen_burst.py > burst.csv     (numpy, scipy; about a minute)
     python3 gen_burst.py --sampling       prints how far scipy's bilinear filter on the saw-tooth
                                           sampled at 1, 2, 5 kHz is from the exact values (the
                                           sampling error budget quoted in tests/burst.rs)
"""
import sys

import numpy as np
import scipy
from scipy import signal

TAU = 2 * np.pi
F = 100.0 / TAU  # Hz
RECORD_S = 60.0
FIRST_S = 1.0
REPEAT_S = 10.0
TAU_S = 1.0
ROWS = [("Wk", 1), ("Wk", 2), ("Wk", 4), ("Wk", 8), ("Wk", 16), ("Wk", "continuous"), ("band-limiting", 1)]


def polynomials(weighting):
    """(numerator without the high pass's s², denominator) in s, from ISO 2631-1 Table A.2."""
    f1, f2, f3, f4, q4, f5, q5, f6, q6 = 0.4, 100, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91
    w1, w2, w3, w4, w5, w6 = (TAU * f for f in (f1, f2, f3, f4, f5, f6))
    q = 1 / np.sqrt(2)
    num = np.array([w2**2])
    den = np.polymul([1, w1 / q, w1**2], [1, w2 / q, w2**2])
    if weighting == "Wk":
        num = np.polymul(num, [1 / w3, 1])
        den = np.polymul(den, [1 / w4**2, 1 / (q4 * w4), 1])
        num = np.polymul(num, [1, w5 / q5, w5**2])
        den = np.polymul(den, [1, w6 / q6, w6**2])
    return num, den


def events(cycles):
    """(ramps, steps): ramp slope changes (time, slope) and jumps (time, size) of the signal."""
    if cycles == "continuous":
        starts, n = [0.0], int(np.ceil(RECORD_S * F)) + 1
    else:
        starts, n = list(np.arange(FIRST_S, RECORD_S, REPEAT_S)), cycles
    ramps, steps = [], []
    for s in starts:
        ramps.append((s, 2 * F))
        ramps.append((s + n / F, -2 * F))
        steps.extend((s + (k + 0.5) / F, -2.0) for k in range(n))
    keep = lambda ev: [(t, a) for t, a in ev if t < RECORD_S]
    return keep(ramps), keep(steps)


def exact_response(weighting, cycles, fs):
    num, den = polynomials(weighting)
    poles = np.roots(den)
    assert np.min(np.abs(poles[:, None] - poles[None, :]) + np.eye(len(poles)) * 1e9) > 1e-6
    # Residues of N/D at each simple pole: the ramp response is Σ r e^{p t}, the step response
    # (one more s) Σ r p e^{p t}.
    residues = np.polyval(num, poles) / np.polyval(np.polyder(den), poles)
    ramps, steps = events(cycles)
    n = int(round(RECORD_S * fs))
    y = np.zeros(n)
    for p, r in zip(poles, residues):
        u = np.zeros(n, dtype=complex)
        for kind, ev in ((1.0, ramps), (p, steps)):
            for t_e, a in ev:
                m = int(np.ceil(t_e * fs - 1e-9))
                if m < n:
                    u[m] += a * r * kind * np.exp(p * (m / fs - t_e))
        y += signal.lfilter([1.0], [1.0, -np.exp(p / fs)], u).real
    return y


def sampled_signal(cycles, fs):
    t = np.arange(int(round(RECORD_S * fs))) / fs
    x = np.zeros_like(t)
    if cycles == "continuous":
        spans = [(0.0, RECORD_S)]
    else:
        spans = [(s, s + cycles / F) for s in np.arange(FIRST_S, RECORD_S, REPEAT_S)]
    for a, b in spans:
        m = (t >= a) & (t < b)
        x[m] = 2 * np.mod(F * (t[m] - a) + 0.5, 1.0) - 1
    return x


def bilinear_response(weighting, cycles, fs):
    num, den = polynomials(weighting)
    num = np.polymul(num, [1, 0, 0])
    z, p, k = signal.tf2zpk(num, den)
    sos = signal.zpk2sos(*signal.bilinear_zpk(z, p, k, fs))
    return signal.sosfilt(sos, sampled_signal(cycles, fs))


def metrics(y, fs):
    rms = np.sqrt(np.mean(y**2))
    vdv = (np.sum(y**4) / fs) ** 0.25
    window = int(round(TAU_S * fs))
    c = np.concatenate([[0.0], np.cumsum(y**2) / fs])
    idx = np.arange(1, len(c))
    lin = np.sqrt(np.max(c[idx] - c[np.maximum(idx - window, 0)]) / TAU_S)
    # Exponential running mean square (1/τ) ∫ a² e^{(ξ−t)/τ} dξ, trapezoid rule per step.
    alpha = np.exp(-1 / (TAU_S * fs))
    y2 = y**2
    drive = (y2 + alpha * np.concatenate([[0.0], y2[:-1]])) / (2 * TAU_S * fs)
    expo = np.sqrt(signal.lfilter([1.0], [1.0, -alpha], drive).max())
    return np.array([rms, vdv, lin, expo])


def sampling_error():
    for fs in (1000.0, 2000.0, 5000.0):
        worst = 0.0
        for weighting, cycles in ROWS:
            ref = metrics(exact_response(weighting, cycles, 100_000.0), 100_000.0)
            dev = metrics(bilinear_response(weighting, cycles, fs), fs) / ref - 1
            worst = max(worst, np.max(np.abs(dev)))
            print(f"{fs:.0f} Hz {weighting} {cycles}: {np.round(100 * dev, 3)} %")
        print(f"{fs:.0f} Hz worst {100 * worst:.3f} %")


def main():
    if "--sampling" in sys.argv[1:]:
        sampling_error()
        return
    out, worst = [], 0.0
    for weighting, cycles in ROWS:
        ref = metrics(exact_response(weighting, cycles, 100_000.0), 100_000.0)
        check = metrics(bilinear_response(weighting, cycles, 200_000.0), 200_000.0)
        worst = max(worst, np.max(np.abs(check / ref - 1)))
        out.append((weighting, cycles, ref))
        print(weighting, cycles, ref, check / ref - 1, file=sys.stderr)
    print(f"# gen_burst.py (numpy {np.__version__}, scipy {scipy.__version__}): ISO 8041-1 saw-tooth")
    print("# burst test, exact analog response; bilinear at 200 kHz agrees within "
          f"{worst:.1e} (relative). Regenerate: python3 gen_burst.py > burst.csv")
    print("weighting,cycles,rms,vdv,mtvv_linear,mtvv_exponential")
    for weighting, cycles, ref in out:
        print(f"{weighting},{cycles}," + ",".join(f"{v:.7e}" for v in ref))


if __name__ == "__main__":
    main()
