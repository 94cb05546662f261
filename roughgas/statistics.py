"""Standard errors of means of correlated time series (the DSMC's and MD's steady averages).

A sampled series x_1 .. x_n (one value per sweep) is autocorrelated over the relaxation time of
the observable: var(mean) = sigma^2 tau_int / n, with tau_int = 1 + 2 sum_t rho(t) the integrated
autocorrelation time in samples.  Two estimates of tau_int, and the larger is used:

- Sokal's windowed sum (the sum runs to the smallest M >= C tau_int(M)); nonparametric, but
  biased low and noisy when the window holds few correlation times;
- the AR(1) form g(rho1, n) = (1 + p)/(1 - p) - 2 p (1 - p^n) / (n (1 - p)^2) from the lag-1
  autocorrelation with Kendall's bias correction p = rho1 + (1 + 4 rho1)/n; one relaxing mode
  describes the DSMC's r and cos2 series well, and this stays unbiased for short windows.

The sample variance is corrected for the same finite window: sigma^2 = s^2 (n - 1)/(n - tau).
Measured against the scatter of 200 independent runs (reports/dsmc-validation.md), the z-scores
have variance 1.0-1.2 from n/tau_int ~ 8 on, where ten batch means gave 1.4-3.5.  The effective
number of independent samples is n / tau_int; below MIN_EFFECTIVE the error is flagged.
"""

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["MeanError", "ar1_time", "autocorrelation", "integrated_time", "mean_error", "mean_variance"]

WINDOW_C = 6.0  # Sokal's window constant
MIN_EFFECTIVE = 10.0  # below this many independent samples an error bar is itself uncertain


@dataclass(frozen=True)
class MeanError:
    """The mean of a correlated series with its standard error; the result of `mean_error`.

    var(mean) = sigma^2 tau_int/n with tau_int the integrated autocorrelation time in samples;
    the error is flagged unreliable below MIN_EFFECTIVE = 10 effective independent samples.

    Parameters
    ----------
    mean : float or None
        The sample mean; None for an empty series.
    stderr : float or None
        The standard error of the mean; None for fewer than 4 samples.
    tau_int : float or None
        The integrated autocorrelation time, in samples (>= 1); None for fewer than 4 samples.
    samples : int
        The number n of samples.

    See Also
    --------
    mean_error : The function that computes it.

    Examples
    --------
    >>> from roughgas import statistics
    >>> m = statistics.MeanError(mean=1.0, stderr=0.1, tau_int=5.0, samples=100)
    >>> m.effective, m.reliable
    (20.0, True)
    """

    mean: float | None
    stderr: float | None
    tau_int: float | None  # integrated autocorrelation time, in samples
    samples: int

    @property
    def effective(self):
        """The effective number of independent samples, n/tau_int (None without tau_int)."""
        return None if not self.tau_int else self.samples / self.tau_int

    @property
    def reliable(self):
        """Whether the error bar rests on at least MIN_EFFECTIVE = 10 independent samples."""
        return self.effective is not None and self.effective >= MIN_EFFECTIVE

    def info(self):
        """Describe how the error was estimated, for a run's ``errors`` record.

        Returns
        -------
        dict
            ``tau_int_samples``, ``effective_samples``, ``reliable`` and ``method``.
        """
        return {
            "tau_int_samples": self.tau_int,
            "effective_samples": self.effective,
            "reliable": self.reliable,
            "method": "autocorrelation: max(Sokal window, bias-corrected AR(1))",
        }


def autocorrelation(x):
    """Compute the normalised autocorrelation rho(t) of a series, t = 0 .. n-1, by FFT.

    rho(t) = C(t)/C(0) with C(t) = sum_s (x_s - mean)(x_(s+t) - mean), the sum over the
    n - t available pairs (zero-padded FFT, no wrap-around).

    Parameters
    ----------
    x : array_like
        The series, 1-d, at least one sample.

    Returns
    -------
    numpy.ndarray
        The autocorrelation rho(0) = 1, ..., rho(n-1); all zeros for a constant series.

    See Also
    --------
    integrated_time : The integrated autocorrelation time from rho.

    Examples
    --------
    >>> from roughgas import statistics
    >>> statistics.autocorrelation([1.0, -1.0, 1.0, -1.0]).round(4).tolist()
    [1.0, -0.75, 0.5, -0.25]
    """
    x = np.asarray(x, float) - np.mean(x)
    n = len(x)
    f = np.fft.rfft(x, 2 * n)
    acf = np.fft.irfft(f * np.conj(f))[:n]
    return acf / acf[0] if acf[0] > 0 else np.zeros(n)


def integrated_time(x, c=WINDOW_C):
    """Estimate the integrated autocorrelation time by Sokal's windowed sum.

    tau_int = 1 + 2 sum_(t=1..M) rho(t), with the window M the smallest lag such that
    M >= c tau_int(M) (the last lag if there is none); nonparametric, but biased low and noisy
    when the window holds few correlation times.

    Parameters
    ----------
    x : array_like
        The series, 1-d.
    c : float, default WINDOW_C = 6.0
        Sokal's window constant.

    Returns
    -------
    float
        The integrated autocorrelation time in samples, at least 1.

    See Also
    --------
    ar1_time : The AR(1) estimate; `mean_error` uses the larger of the two.

    Examples
    --------
    >>> import numpy as np
    >>> from scipy.signal import lfilter
    >>> from roughgas import statistics
    >>> rng = np.random.default_rng(0)
    >>> x = lfilter([1.0], [1.0, -0.9], rng.random(20000) - 0.5)  # AR(1), tau_int = 19
    >>> round(statistics.integrated_time(x))
    20
    """
    rho = autocorrelation(x)
    if not np.any(rho):
        return 1.0
    taus = 2.0 * np.cumsum(rho) - 1.0
    m = np.arange(len(taus))
    ok = m >= c * taus
    w = int(np.argmax(ok)) if np.any(ok) else len(taus) - 1
    return float(max(taus[w], 1.0))


def ar1_time(x):
    """Estimate the integrated autocorrelation time of a series as an AR(1) process.

    From the lag-1 autocorrelation rho1 with Kendall's bias correction p = rho1 + (1 + 4 rho1)/n
    (clipped to [-0.99, 0.999]), the finite-n form
    g(p, n) = (1 + p)/(1 - p) - 2 p (1 - p^n)/(n (1 - p)^2).

    Parameters
    ----------
    x : array_like
        The series, 1-d, at least one sample.

    Returns
    -------
    float
        The integrated autocorrelation time in samples; 1 for a constant series.

    See Also
    --------
    integrated_time : Sokal's windowed estimate.

    Examples
    --------
    >>> import numpy as np
    >>> from scipy.signal import lfilter
    >>> from roughgas import statistics
    >>> rng = np.random.default_rng(0)
    >>> x = lfilter([1.0], [1.0, -0.9], rng.random(20000) - 0.5)  # AR(1), tau_int = 19
    >>> round(statistics.ar1_time(x))
    19
    """
    x = np.asarray(x, float) - np.mean(x)
    n = len(x)
    den = float(np.dot(x, x))
    if den == 0.0:
        return 1.0
    r1 = float(np.dot(x[1:], x[:-1])) / den
    p = min(max(r1 + (1.0 + 4.0 * r1) / n, -0.99), 0.999)  # Kendall's bias correction
    return (1.0 + p) / (1.0 - p) - 2.0 * p * (1.0 - p**n) / (n * (1.0 - p) ** 2)


def mean_variance(x, tau):
    """Compute the variance of the mean of a correlated series for a given tau_int.

    var(mean) = sigma^2 tau_int/n with the sample variance corrected for the finite window,
    sigma^2 = s^2 (n - 1)/(n - tau_int); tau_int is capped at n - 1.  `mean_error` uses it with
    its own tau_int.

    Parameters
    ----------
    x : array_like
        The series, one value per sampling instant, 1-d, at least 2 samples.
    tau : float
        The integrated autocorrelation time in samples, >= 1.

    Returns
    -------
    float
        The variance of the series' mean.

    Examples
    --------
    >>> from roughgas import statistics
    >>> statistics.mean_variance([1.0, 2.0, 3.0, 4.0], 1.0)
    0.4166666666666667
    """
    x = np.asarray(x, float)
    n = len(x)
    tau = min(tau, n - 1.0)
    var = float(np.var(x, ddof=1)) * (n - 1) / (n - tau)
    return var * tau / n


def mean_error(x):
    """Compute the mean of a correlated series with its standard error.

    var(mean) = sigma^2 tau_int/n, tau_int the larger of `integrated_time` and `ar1_time`
    (capped at n - 1), and the sample variance corrected for the finite window,
    sigma^2 = s^2 (n - 1)/(n - tau_int).  Used for the steady averages of the DSMC and the MD.

    Parameters
    ----------
    x : array_like
        The series, one value per sampling instant, 1-d.

    Returns
    -------
    MeanError
        The mean (None for an empty series), the standard error and tau_int (None for fewer
        than 4 samples), and the number of samples.

    See Also
    --------
    integrated_time : Sokal's windowed estimate of tau_int.
    ar1_time : The AR(1) estimate of tau_int.

    Examples
    --------
    >>> import numpy as np
    >>> from scipy.signal import lfilter
    >>> from roughgas import statistics
    >>> rng = np.random.default_rng(0)
    >>> x = lfilter([1.0], [1.0, -0.9], rng.random(20000) - 0.5)  # AR(1), tau_int = 19
    >>> m = statistics.mean_error(x)
    >>> round(m.tau_int), round(m.stderr, 3), m.reliable
    (20, 0.021, True)
    >>> statistics.mean_error([1.0, 2.0])
    MeanError(mean=1.5, stderr=None, tau_int=None, samples=2)
    """
    x = np.asarray(x, float)
    n = len(x)
    if n == 0:
        return MeanError(None, None, None, 0)
    if n < 4:
        return MeanError(float(x.mean()), None, None, n)
    tau = min(max(integrated_time(x), ar1_time(x), 1.0), n - 1.0)
    return MeanError(float(x.mean()), math.sqrt(mean_variance(x, tau)), tau, n)
