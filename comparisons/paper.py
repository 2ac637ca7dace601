"""Numbers quoted in the text of Mazzei, Argento & Scott (1999), by case.

Only values printed in the paper are here; figure contents are not available (notes.md).
"""

NATURAL_FREQUENCIES = {  # section 6: nu_n1, nu_n2 (predominantly rigid), nu_n3, nu_n4
    "laboratory": (0.067, 0.121, 1.564, 1.569),
    "automotive": (0.036, 0.074, 1.563, 1.565),
}

DAMPING_RATIOS = {  # sections 5 and 6: (zeta_1 for gamma, zeta_2 for beta) as printed
    "laboratory": (0.001, 0.001),
    "automotive": (0.007, 0.003),
}

# Section 7, Fig 15: laboratory, Gamma = 0.0002, nu = 0.067, non-linear rigid model.
FIG15 = {"nu": 0.067, "gamma": 0.0002, "amplitude_deg": 43.0}

# Section 8, Figs 16-18: laboratory, Gamma = 0.0002, zero initial conditions.
FORCED = {
    "gamma": 0.0002,
    "nu_candidate": 0.0605,  # = nu_n2 / 2 with the paper's nu_n2 = 0.121 (eq 41)
    "nu_off": 0.04,
    "nonlinear_steady_deg": 28.0,
    "midspan_flexible_mm": 0.70,
    "midspan_rigid_mm": 0.23,
    "midspan_static_mm": 0.53,
    "nu_flexible_candidate": 0.7815,  # = 1.5630 / 2
}

# Section 6: zone widths in rpm.
LAB_WIDTHS_0_0008 = {"IV": 47.0, "I": 18.0, "III": 54.0, "II": 11.0}
AUTO_WIDTHS_0_0002 = {"I": 101.0, "III": 76.0, "II": 25.0}
