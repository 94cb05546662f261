"""Hand-written numpy transcription of the printed formulas, eqs. (13), (15)-(18), (93)-(96).

Benchmark baseline only: the package never uses this module (formulas live in generated/).
"""

import numpy as np


def printed_coefficients(eps_n, eps_t, q):
    en = 0.5 * (1.0 + eps_n)
    et = 0.5 * q * (1.0 - eps_t) / (1.0 + q)
    y = et / q
    e2 = et * et
    return {
        "A": en * (1 - en) + et * (1 - et),
        "B": e2 / q,
        "C": y * (1 - y),
        "A0": 16 / 3 * e2 * y * (2 * y - 1)
        - 2 / 3 * e2 / q * (8 * y - 3)
        + y * (y - 1) / 3
        + 8 / 3 * y * (y - 1) * en * (en - 1),
        "B0": e2 / q * (16 * y * (y - 1) + 5) / 3,
        "C0": 2 / 3 * e2 / q * (8 * et * (et - 1) + 4 * en * (en - 1) + 3),
        "A1": -8 * e2 * y * (2 * y - 1)
        + e2 / q * (24 * y - 37) / 3
        - 5 / 6 * y * (9 * y - 29)
        - 4 * en * en * y * (y - 1)
        + 4 / 3 * en * y * (3 * y - 14)
        - 12 * et * en
        + 22 * (et + en)
        - 6 * (e2 + en * en),
        "B1": -2 / 3 * e2 / q * (8 * y * (y - 1) + 1),
    }


def printed_steady_state(eps_n, eps_t, q):
    c = printed_coefficients(eps_n, eps_t, q)
    u = (c["A"] - c["C"]) / (2 * c["B"])
    r = u + np.sqrt(1 + u * u)
    x = -(c["A0"] + c["B0"] * r + c["C0"] / r) / (c["A1"] + c["B1"] * r - 40 * c["C"] + 40 * c["B"] / r)
    return r, 1 / 3 + 6 / 5 * x
