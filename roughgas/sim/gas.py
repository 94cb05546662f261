"""The gas of one simulation: (eps_n, eps_t, q) validated once, with the eta's of eq. (def_etaeta)
and the exact complements 1 - eps_t, 1 + eps_t (roughgas.parameters, the one eps -> eta map)."""

from dataclasses import dataclass

from .. import parameters


@dataclass(frozen=True)
class Gas:
    """One rough inelastic gas, validated: build it with Gas.of(eps_n, eps_t, q)."""

    eps_n: float
    eps_t: float
    q: float
    one_minus_eps_t: float
    one_plus_eps_t: float
    eta_n: float  # (1 + eps_n)/2, eq. (def_etaeta)
    eta_t: float  # (q/2)(1 - eps_t)/(1 + q), eq. (def_etaeta)

    @classmethod
    def of(cls, eps_n, eps_t, q):
        """Validate scalar (eps_n, eps_t, q); ValueError naming the parameter and its range."""
        for name, v in (("eps_n", eps_n), ("eps_t", eps_t), ("q", q)):
            if hasattr(v, "__len__"):
                raise ValueError(f"{name} of a simulation must be one number; got {v!r}")
        p = parameters.accurate(eps_n, eps_t, q)
        return cls(
            eps_n=float(eps_n),
            eps_t=float(eps_t),
            q=float(q),
            one_minus_eps_t=1.0 - float(eps_t),
            one_plus_eps_t=1.0 + float(eps_t),
            eta_n=float(p["eta_n"]),
            eta_t=float(p["eta_t"]),
        )

    @property
    def point(self):
        return (self.eps_n, self.eps_t, self.q)

    @property
    def smooth(self):
        """eps_t = 1: no torque, the spins never change."""
        return self.one_minus_eps_t == 0.0

    @property
    def conservative(self):
        """eps_n = 1 and |eps_t| = 1: no energy is lost."""
        return self.eps_n == 1.0 and (self.one_minus_eps_t == 0.0 or self.one_plus_eps_t == 0.0)
