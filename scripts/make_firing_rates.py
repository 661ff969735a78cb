#!/usr/bin/env python3
"""Builds the 13 and 22 deg abducens (LR) motoneuron firing-rate profiles in data/firing-rates/.

The OpenEyeSim paper drove its saccades with monkey recordings (Sylvestre & Cullen 1999) that are
not public. These profiles are constructed instead, from the first-order motoneuron law those
authors fitted: rate = r0 + k*theta + r*dtheta/dt, with r0 = 200 Hz (the seed's eq. 7 offset: the
rate at zero position), k = 4 (spikes/s)/deg and r = 1 (spikes/s)/(deg/s) (representative of
their population averages), along a minimum-jerk saccade theta(t) = A*(10s^3 - 15s^4 + 6s^5) of
duration D = 2.2*A + 21 ms (the human main sequence), starting at t = 50 ms, sampled at 1 kHz over
0.4 s. Run: python3 scripts/make_firing_rates.py
"""
import os

R0, K, R_V = 200.0, 4.0, 1.0
ONSET, LENGTH, DT = 0.05, 0.4, 0.001
here = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data", "firing-rates")
os.makedirs(here, exist_ok=True)
for amplitude in (13, 22):
    duration = (2.2 * amplitude + 21) / 1000.0
    with open(os.path.join(here, f"lr-{amplitude}deg.csv"), "w") as out:
        out.write("time_s,rate_hz\n")
        for i in range(int(round(LENGTH / DT)) + 1):
            t = i * DT
            s = min(max((t - ONSET) / duration, 0.0), 1.0)
            theta = amplitude * (10 * s**3 - 15 * s**4 + 6 * s**5)
            dtheta = amplitude * (30 * s**2 - 60 * s**3 + 30 * s**4) / duration if 0 < s < 1 else 0.0
            out.write(f"{t:.3f},{R0 + K * theta + R_V * dtheta:.3f}\n")
