#!/usr/bin/env python3
"""Writes released_beam.csv: the static deflection of the 25 m simply supported beam of
free_vibration.toml (EI = 8.323e9 N m^2) under P = 1 MN at mid-span, from the closed form
w(x) = P x (3 L^2 - 4 x^2) / (48 EI) for x <= L/2 (mirrored), and its slope, every 5 cm."""
from pathlib import Path

L, EI, P = 25.0, 8.323e9, 1e6
rows = ["# static deflection under 1 MN at mid-span of a 25 m simply supported beam (EI = 8.323e9 N m^2)",
        "x_m,deflection_m,slope_rad"]
for i in range(501):
    x = i * 0.05
    s = min(x, L - x)
    w = P * s * (3 * L * L - 4 * s * s) / (48 * EI)
    d = P * (3 * L * L - 12 * s * s) / (48 * EI) * (1 if x <= L / 2 else -1)
    rows.append(f"{x:.2f},{w:.17g},{d:.17g}")
Path(__file__).with_name("released_beam.csv").write_text("\n".join(rows) + "\n")
