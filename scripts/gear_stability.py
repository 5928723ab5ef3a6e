#!/usr/bin/python3
"""Spectral radius of the Gear-5 (six-value, second-order) predictor-corrector
applied to the undamped oscillator x'' = -x, against h = omega dt.
Source of TimeIntegrator::stability_limit (engine/src/integrators.cpp).
usage: /usr/bin/python3 scripts/gear_stability.py   (needs python3-numpy)"""
from math import comb
import numpy as np

def spectral_radius(h, c0):
    c = np.array([c0, 251 / 360, 1, 11 / 18, 1 / 6, 1 / 60])
    pascal = np.array([[comb(j, i) if j >= i else 0 for j in range(6)] for i in range(6)], float)
    e0 = np.eye(6)[0]; e2 = np.eye(6)[2]
    # after prediction r -> P r, the corrector adds c * (h^2/2 * a(r0) - r2), a = -x
    return max(abs(np.linalg.eigvals((np.eye(6) + np.outer(c, -h * h / 2 * e0 - e2)) @ pascal)))

for c0, label in ((3 / 16, "c0 = 3/16 (position-only forces)"), (3 / 20, "c0 = 3/20 (velocity-dependent forces)")):
    hs = np.linspace(0.001, 1.0, 1000)
    unstable = [h for h in hs if spectral_radius(h, c0) > 1 + 1e-12]
    print(f"{label}: first h with radius > 1: {unstable[0]:.3f}")
    for h in (0.1, 0.2, 0.3, 0.4, 0.5, 0.7, 1.0):
        print(f"  omega dt = {h:.2f}: radius - 1 = {spectral_radius(h, c0) - 1:+.2e}")
