"""The functions F whose collision averages the appendix tabulates, eqs. (43)-(85) and Sec. A.2.

These are definitions (what is inside the brackets), not results; both the derivation and the
transcription of the printed formulas use them.  Names follow the printed bracket.
"""

from .model import N_HAT, V, W, cross, dot, v, w

n = N_HAT
nxv, nxW = cross(n, v), cross(n, W)


def _sq(p):
    return dot(p, p)


OBSERVABLES = {
    "(v.w)^2": dot(v, w) ** 2,
    "(V.w)^2": dot(V, w) ** 2,
    "(n.v)^2 (n.w)^2": dot(n, v) ** 2 * dot(n, w) ** 2,
    "(n.V)^2 (n.w)^2": dot(n, V) ** 2 * dot(n, w) ** 2,
    "[(nxW).w]^2": dot(nxW, w) ** 2,
    "[(nxv).V]^2": dot(nxv, V) ** 2,
    "(n.v)(n.w)(v.w)": dot(n, v) * dot(n, w) * dot(v, w),
    "(n.V)(n.w)(V.w)": dot(n, V) * dot(n, w) * dot(V, w),
    "v^2 (nxW)^2": _sq(v) * _sq(nxW),
    "V^2 (nxW)^2": _sq(V) * _sq(nxW),
    "v^2 (nxv)^2": _sq(v) * _sq(nxv),
    "V^2 (nxv)^2": _sq(V) * _sq(nxv),
    "v^2 w^2": _sq(v) * _sq(w),
    "(n.v)^2 w^2": dot(n, v) ** 2 * _sq(w),
    "(n.v)^2 (nxW)^2": dot(n, v) ** 2 * _sq(nxW),
    "[(nxv).W]^2": dot(nxv, W) ** 2,
    "(n.v)^2 (nxv)^2": dot(n, v) ** 2 * _sq(nxv),
    "(nxW)^2 w^2": _sq(nxW) * _sq(w),
    "(nxW)^2 W^2": _sq(nxW) * _sq(W),
    "(nxW)^4": _sq(nxW) ** 2,
    "(nxW)^2 (nxv)^2": _sq(nxW) * _sq(nxv),
    "(nxW)^2": _sq(nxW),
    "(v.w)(V.W)": dot(v, w) * dot(V, W),
    "(n.v)(n.w)(V.W)": dot(n, v) * dot(n, w) * dot(V, W),
    "(n.V)(n.W)(v.w)": dot(n, V) * dot(n, W) * dot(v, w),
    "(n.v)(n.V)(n.w)(n.W)": dot(n, v) * dot(n, V) * dot(n, w) * dot(n, W),
    "[(nxv).V][(nxW).w]": dot(nxv, V) * dot(nxW, w),
    "(n.w)(n.W)(v.V)": dot(n, w) * dot(n, W) * dot(v, V),
    "[(nxv).w][(nxW).V]": dot(nxv, w) * dot(nxW, V),
}

_ZERO = [
    "(v.w)^2", "(V.w)^2", "(n.v)^2 (n.w)^2", "(n.V)^2 (n.w)^2", "[(nxW).w]^2", "[(nxv).V]^2",
    "(n.v)(n.w)(v.w)", "(n.V)(n.w)(V.w)", "v^2 (nxW)^2", "V^2 (nxW)^2", "v^2 (nxv)^2",
    "V^2 (nxv)^2", "v^2 w^2", "(n.v)^2 w^2", "(n.v)^2 (nxW)^2", "[(nxv).W]^2", "(n.v)^2 (nxv)^2",
    "(nxW)^2 w^2", "(nxW)^2 W^2", "(nxW)^4", "(nxW)^2 (nxv)^2",
]  # fmt: skip
_EVEN = [
    "(v.w)^2", "(V.w)^2", "(n.v)^2 (n.w)^2", "(n.V)^2 (n.w)^2", "[(nxW).w]^2", "(n.v)(n.w)(v.w)",
    "(n.V)(n.w)(V.w)", "v^2 (nxW)^2", "V^2 (nxW)^2", "(n.v)^2 (nxW)^2", "[(nxv).W]^2",
    "(nxW)^2 w^2", "(nxW)^2 W^2", "(nxW)^4", "(nxW)^2 (nxv)^2",
]  # fmt: skip
_ODD = [
    "(v.w)(V.W)", "(n.v)(n.w)(V.W)", "(n.V)(n.W)(v.w)", "(n.v)(n.V)(n.w)(n.W)",
    "[(nxv).V][(nxW).w]", "(n.w)(n.W)(v.V)", "[(nxv).w][(nxW).V]",
]  # fmt: skip

# Tabulated averages: row id -> (observable name, average kind).
TABLE = {
    **{f"eq:{43 + i}": (name, "0") for i, name in enumerate(_ZERO)},
    **{f"eq:{64 + i}": (name, "even") for i, name in enumerate(_EVEN)},
    **{f"eq:{79 + i}": (name, "odd") for i, name in enumerate(_ODD)},
    "sec:A.2": ("(nxW)^2", "even"),
}
