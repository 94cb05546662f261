"""The gas of one simulation: (eps_n, eps_t, q) validated once, with the eta's of eq. (def_etaeta)
and the exact complements 1 - eps_t, 1 + eps_t (roughgas.parameters, the one eps -> eta map)."""

from dataclasses import dataclass

from .. import parameters

__all__ = ["Gas"]


@dataclass(frozen=True)
class Gas:
    """One rough inelastic gas, validated: build it with `Gas.of`.

    The parameters of the collision rule, eqs. (2), (3), (def_delta), with eta_n and eta_t of
    eq. (def_etaeta) from roughgas.parameters (the one eps -> eta map) and the complements
    1 - eps_t and 1 + eps_t kept exact, so that the smooth (eps_t = 1) and perfectly rough
    (eps_t = -1) limits are tested without rounding.  Immutable; the constructor does not
    validate, `Gas.of` does.

    Parameters
    ----------
    eps_n : float
        Normal coefficient of restitution, in [0, 1].
    eps_t : float
        Tangential coefficient of restitution, in [-1, 1] (1 smooth, -1 perfectly rough).
    q : float
        Reduced moment of inertia, q > 0 with I = q m a^2 (2/5 for homogeneous spheres).
    one_minus_eps_t : float
        1 - eps_t, in [0, 2].
    one_plus_eps_t : float
        1 + eps_t, in [0, 2].
    eta_n : float
        (1 + eps_n)/2, eq. (def_etaeta), in [1/2, 1].
    eta_t : float
        (q/2)(1 - eps_t)/(1 + q), eq. (def_etaeta), in [0, q/(1 + q)].

    See Also
    --------
    roughgas.parameters.accurate : The validation and the eps -> eta map it uses.

    Examples
    --------
    >>> from roughgas.sim import Gas
    >>> gas = Gas.of(0.9, 0.5, 0.4)
    >>> gas.eta_n, round(gas.eta_t, 6), gas.smooth
    (0.95, 0.071429, False)
    """

    eps_n: float
    eps_t: float
    q: float
    one_minus_eps_t: float
    one_plus_eps_t: float
    eta_n: float  # (1 + eps_n)/2, eq. (def_etaeta)
    eta_t: float  # (q/2)(1 - eps_t)/(1 + q), eq. (def_etaeta)

    @classmethod
    def of(cls, eps_n, eps_t, q):
        """Validate one point (eps_n, eps_t, q) and build its Gas.

        The parameters of eqs. (2), (3) are checked by roughgas.parameters.accurate, which maps
        them to eta_n and eta_t of eq. (def_etaeta) with the exact complements of eps_t.  A
        simulation runs one point: arrays are refused.

        Parameters
        ----------
        eps_n : float
            Normal coefficient of restitution, in [0, 1].
        eps_t : float
            Tangential coefficient of restitution, in [-1, 1] (1 smooth, -1 perfectly rough).
        q : float
            Reduced moment of inertia, q > 0 with I = q m a^2.

        Returns
        -------
        Gas
            The validated gas, with the eta's of eq. (def_etaeta).

        Raises
        ------
        ValueError
            Naming the parameter: a list or array instead of one number, or a value out of
            its range (with the range).

        Examples
        --------
        >>> from roughgas.sim import Gas
        >>> Gas.of(1.0, -1.0, 0.4).conservative
        True
        >>> Gas.of(0.9, 1.5, 0.4)
        Traceback (most recent call last):
        ...
        ValueError: eps_t ...
        """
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
        """The point (eps_n, eps_t, q), as a tuple of floats."""
        return (self.eps_n, self.eps_t, self.q)

    @property
    def smooth(self):
        """Whether the spheres are smooth, eps_t = 1: no torque, the spins never change."""
        return self.one_minus_eps_t == 0.0

    @property
    def conservative(self):
        """Whether no energy is lost: eps_n = 1 and ``|eps_t| = 1``."""
        return self.eps_n == 1.0 and (self.one_minus_eps_t == 0.0 or self.one_plus_eps_t == 0.0)
