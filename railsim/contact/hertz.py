"""Hertzian normal contact of a wheel on a rail: contact ellipse, peak pressure, elastic approach.

Theory: Johnson, *Contact Mechanics* (1985), ch. 4 (Hertz theory, the elliptical contact), and the m, n
coefficients of Hertz as tabulated by Timoshenko & Goodier, *Theory of Elasticity* (2nd ed. 1951, the general case
of two bodies in contact):

    m^3 = 2 E(e) / (pi k^2),   n^3 = 2 k E(e) / pi,   k = b'/a' = sqrt(1 - e^2) <= 1

where a' >= b' are the major and minor semi-axes and K(e), E(e) the complete elliptic integrals of the first and
second kind.  The ratio of the relative curvatures fixes the eccentricity (Johnson ch. 4):

    B/A = ((a'/b')^2 E(e) - K(e)) / (K(e) - E(e))      (B >= A; the major axis lies along the smaller curvature A)

which railsim solves exactly by bisection in ln(a'/b') (the left side is monotonic), not from a table.  Then

    c = (3 N / (4 E* (A + B)))^(1/3),  a' = m c,  b' = n c,  p0 = 3 N / (2 pi a' b'),  delta = p0 b' K(e) / E*

with 1/E* = 2 (1 - nu^2) / E for two bodies of the same steel.  For A = B the contact is circular and these reduce to
the sphere on a plane, a = (3 N R / (4 E*))^(1/3), delta = a^2 / R.

Conventions (railsim, ISO 8855 contact frame): x along the rolling direction, y lateral in the tangent plane.  Radii are
convex positive, concave negative, ``math.inf`` for flat; the rail is straight along the track (its longitudinal
radius is infinite).  The principal axes of wheel and rail are assumed aligned (no yaw of the curvature axes), as in
the usual wheel-rail Hertz treatment (Iwnicki (ed.), Handbook of Railway Vehicle Dynamics, 2006, ch. 4).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq
from scipy.special import ellipe, ellipkm1

from railsim.errors import InputError
from railsim.ops import NUMPY

#: Steel defaults (railsim's assumption, the usual wheel/rail steel values, e.g. Iwnicki 2006 ch. 4): E = 210 GPa,
#: nu = 0.3.  The shear modulus then follows from isotropy, G = E / (2 (1 + nu)) = 80.77 GPa.
STEEL_E = 2.1e11  # Pa
STEEL_NU = 0.3  # -
STEEL_G = STEEL_E / (2.0 * (1.0 + STEEL_NU))  # Pa

# Semi-axis ratios a'/b' beyond this are so conformal (a curvature ratio B/A of about 5e5) that the half-space
# assumption of Hertz no longer holds; railsim's assumption, far beyond Kalker's table (a/b in 0.1 ... 10).
_MAX_AXIS_RATIO = 1.0e4


@dataclass(frozen=True)
class HertzContact:
    """One Hertzian contact patch (SI units).

    a: semi-axis along the rolling direction x (m); b: lateral semi-axis (m); p0: peak pressure (Pa);
    delta: elastic approach of the two bodies (m); m, n: Hertz coefficients of the major and minor semi-axis;
    theta: the auxiliary angle, cos(theta) = |B - A| / (A + B) (rad); ratio: a / b;
    A, B: relative curvatures along x and y (1/m); stiffness: dN/d(delta) (N/m) at this load.
    """

    a: float
    b: float
    p0: float
    delta: float
    m: float
    n: float
    theta: float
    ratio: float
    A: float
    B: float
    stiffness: float


def relative_curvatures(wheel_rolling_radius, wheel_profile_radius, rail_profile_radius):
    """(A, B): the relative curvatures along x and y, A = (1/R_wx)/2, B = (1/R_wy + 1/R_ry)/2 (1/m).

    The rail is straight along the track, so it adds nothing to A.  ``math.inf`` radii give zero curvature.
    """
    A = 0.5 / np.asarray(wheel_rolling_radius, dtype=float)
    B = 0.5 * (1.0 / np.asarray(wheel_profile_radius, dtype=float) + 1.0 / np.asarray(rail_profile_radius, dtype=float))
    return A, B


def _curvature_ratio(lam):
    """B/A (>= 1) as a function of lam = ln(a'/b') >= 0 (Johnson ch. 4), accurate near lam = 0 and for large lam."""
    k2 = np.exp(-2.0 * lam)  # (b'/a')^2
    e2 = 1.0 - k2  # eccentricity squared, the `m` parameter of scipy's ellipk/ellipe
    K = ellipkm1(k2)  # K(e) with e^2 = 1 - k2, accurate when k2 -> 0
    E = ellipe(e2)
    return (E / k2 - K) / (K - E)


def _ratio_residual(lam, target):
    """ln(B/A)(lam) - target; at lam = 0 (where K - E = 0 / 0) the limit B/A = 1."""
    with np.errstate(invalid="ignore", divide="ignore"):
        value = _curvature_ratio(lam)
    return (math.log(value) if np.isfinite(value) and value > 0 else 0.0) - target


def axis_ratio_from_curvatures(A, B):
    """Semi-axis ratio a'/b' >= 1 of the contact ellipse for relative curvatures A, B > 0 (vectorised).

    Solves Johnson's ch. 4 relation for the eccentricity in lam = ln(a'/b'), to about 1e-13 relative: Brent's
    method for a scalar, bisection (all elements at once) for arrays.
    """
    A = np.asarray(A, dtype=float)
    B = np.asarray(B, dtype=float)
    r = np.maximum(A, B) / np.minimum(A, B)
    target = np.log(r)
    # Greenwood (J. Tribology 107 (1985) 501) gives a'/b' ~ r^(2/3) asymptotically, so ln(a'/b') < ln(r); add a margin.
    hi = target + 1.0
    if r.ndim == 0:
        if r == 1.0:
            return np.float64(1.0)
        lam = brentq(_ratio_residual, 0.0, float(hi), args=(float(target),), xtol=1e-15, rtol=1e-14)
        return np.float64(math.exp(lam))
    lo = np.zeros_like(r)
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        with np.errstate(invalid="ignore", divide="ignore"):
            above = np.log(_curvature_ratio(mid)) > target
        hi = np.where(above, mid, hi)
        lo = np.where(above, lo, mid)
    return np.where(r == 1.0, 1.0, np.exp(0.5 * (lo + hi)))


def hertz_coefficients(A, B):
    """(m, n, k, K, E): Hertz's m, n (Timoshenko & Goodier 1951), k = b'/a' and K(e), E(e) (vectorised)."""
    k = 1.0 / axis_ratio_from_curvatures(A, B)
    k2 = k * k
    K = ellipkm1(k2)
    E = ellipe(1.0 - k2)
    m = np.cbrt(2.0 * E / (math.pi * k2))
    n = np.cbrt(2.0 * k * E / math.pi)
    return m, n, k, K, E


def _check_curvatures(A, B):
    A = np.asarray(A, dtype=float)
    B = np.asarray(B, dtype=float)
    if np.any(~np.isfinite(A)) or np.any(~np.isfinite(B)):
        raise InputError("Hertz contact needs finite radii of curvature (a radius of 0 is a sharp edge, not a profile)")
    if np.any(A <= 0.0):
        raise InputError(
            f"Hertz contact needs a positive relative curvature along the rolling direction, got A = {np.min(A):.4g} "
            "1/m (the wheel rolling radius must be positive and finite)"
        )
    if np.any(B <= 0.0):
        raise InputError(
            f"Hertz contact needs a positive lateral relative curvature, got B = {np.min(B):.4g} 1/m: the concave "
            "wheel profile is as curved as, or more curved than, the convex rail (conformal contact, outside Hertz's "
            "theory)"
        )
    r = np.maximum(A, B) / np.minimum(A, B)
    if np.any(r > _curvature_ratio(math.log(_MAX_AXIS_RATIO))):
        raise InputError(
            f"curvature ratio B/A = {np.max(r):.3g} gives a contact ellipse more elongated than a/b = "
            f"{_MAX_AXIS_RATIO:g}: nearly conformal contact, outside the validity of Hertz's half-space theory"
        )
    return A, B


def _constants(A, B, E, nu):
    """(k_hertz, a_coef, b_coef, m, n) for checked curvatures A, B (arrays)."""
    if not (E > 0.0 and 0.0 <= nu < 0.5):
        raise InputError(f"Hertz contact needs E > 0 and 0 <= nu < 0.5, got E = {E!r} Pa, nu = {nu!r}")
    E_star = E / (2.0 * (1.0 - nu * nu))
    m, n, _, K, _ = hertz_coefficients(A, B)
    c_coef = np.cbrt(3.0 / (4.0 * E_star * (A + B)))  # c = c_coef * N^(1/3)
    major, minor = m * c_coef, n * c_coef
    a_coef = np.where(A <= B, major, minor)
    b_coef = np.where(A <= B, minor, major)
    # delta = p0 b' K / E* with p0 = 3N / (2 pi a' b')  =>  delta = 3 K N^(2/3) / (2 pi E* major_coef)
    delta_coef = 3.0 * K / (2.0 * math.pi * E_star * major)  # delta = delta_coef * N^(2/3)
    return delta_coef**-1.5, a_coef, b_coef, m, n


def hertz_constants(wheel_rolling_radius, wheel_profile_radius, rail_profile_radius, E=STEEL_E, nu=STEEL_NU):
    """Load-independent Hertz constants for the simulator: ``(k_hertz, a_coef, b_coef)`` (vectorised).

    N = k_hertz * delta**1.5 (N, m), a = a_coef * N**(1/3) (along x), b = b_coef * N**(1/3) (lateral).
    Radii as in :func:`hertz`.  Raises InputError (a ValueError) for geometry outside Hertz's theory.
    """
    A, B = _check_curvatures(*relative_curvatures(wheel_rolling_radius, wheel_profile_radius, rail_profile_radius))
    k_hertz, a_coef, b_coef, _, _ = _constants(A, B, E, nu)
    if np.ndim(k_hertz) == 0:
        return float(k_hertz), float(a_coef), float(b_coef)
    return k_hertz, a_coef, b_coef


def hertz(normal_force, wheel_rolling_radius, wheel_profile_radius, rail_profile_radius, E=STEEL_E, nu=STEEL_NU):
    """The Hertzian contact patch of a wheel on a rail (scalar inputs, SI units).

    normal_force N (N, > 0); wheel_rolling_radius R_wx (m); wheel_profile_radius R_wy (m, the wheel's transverse
    profile radius, concave negative, e.g. at the flange root); rail_profile_radius R_ry (m, rail head transverse
    radius, convex positive).  E (Pa) and nu are those of both bodies.  Returns a :class:`HertzContact`.
    """
    N = float(normal_force)
    if not (N > 0.0 and math.isfinite(N)):
        raise InputError(f"Hertz contact needs a positive, finite normal force, got {normal_force!r} N")
    A, B = _check_curvatures(*relative_curvatures(wheel_rolling_radius, wheel_profile_radius, rail_profile_radius))
    k_hertz, a_coef, b_coef, m, n = (float(v) for v in _constants(A, B, E, nu))
    A, B = float(A), float(B)
    a = a_coef * N ** (1.0 / 3.0)
    b = b_coef * N ** (1.0 / 3.0)
    delta = (N / k_hertz) ** (2.0 / 3.0)
    # Hertz's half-space theory needs the patch small against the profile radii.  railsim refuses a lateral semi-axis
    # beyond the smaller lateral radius (railsim's assumption: the patch would then wrap more than a radian of the
    # profile arc, far from the nearly flat patch the theory describes).
    lateral_radius = min(abs(float(wheel_profile_radius)), abs(float(rail_profile_radius)))
    if b > lateral_radius:
        raise InputError(
            f"Hertz contact patch half-width b = {b:.4g} m exceeds the lateral profile radius {lateral_radius:.4g} m: "
            "conformal contact, outside the validity of Hertz's half-space theory"
        )
    return HertzContact(
        a=a,
        b=b,
        p0=3.0 * N / (2.0 * math.pi * a * b),
        delta=delta,
        m=m,
        n=n,
        theta=math.acos(abs(B - A) / (A + B)),
        ratio=a / b,
        A=A,
        B=B,
        stiffness=1.5 * N / delta,  # d/d(delta) of k_hertz delta^1.5
    )


def hertz_normal(penetration, k_hertz, a_coef, b_coef, *, ops=NUMPY):
    """``(N, a, b)`` from the penetration (m) and the constants of :func:`hertz_constants`: the compiled-path law.

    N = k_hertz * delta^1.5 for delta > 0 and 0 otherwise (no adhesion); a, b = coef * N^(1/3) (0 without contact).
    A pure law: ``ops=railsim.ops.CASADI`` accepts casadi symbols.
    """
    delta = ops.fmax(penetration, 0.0)
    N = k_hertz * delta * ops.sqrt(delta)
    # N^(1/3) = k^(1/3) sqrt(delta) for delta >= 0: no fractional power of a value that may be zero.
    size = ops.sqrt(delta) * k_hertz ** (1.0 / 3.0)
    return N, a_coef * size, b_coef * size


def cube_root(x, lo: float, hi: float, *, ops=NUMPY):
    """x^(1/3) for 0 < lo <= x <= hi (known bounds, e.g. a table's range of k_hertz) without a call of pow.

    Halley's iteration y <- y (y^3 + 2x) / (2 y^3 + x) from the fixed guess (lo hi)^(1/6), the geometric middle of
    the range: the relative error r = y / x^(1/3) maps to r (r^3 + 2) / (2 r^3 + 1), i.e. r - 1 to
    (r - 1)^3 / (2 r^3 + 1) (cubic convergence, the error largest for x at a bound), so the number of steps that
    brings the worst case to rounding is found here, in Python, from the bounds alone (3 for the coach's range of
    3.5).  A few multiplications and divisions instead of libm's pow, which cost the compiled right-hand side ~7 %
    of the comfort run (perf, 2026-12-20); the result equals the cube root to within a few ulps
    (tests/contact/test_hertz.py).
    """
    lo, hi = float(lo), float(hi)
    if not (0.0 < lo <= hi < math.inf):
        raise ValueError(f"cube_root needs 0 < lo <= hi < inf, got lo={lo}, hi={hi}")
    guess = (lo * hi) ** (1.0 / 6.0)
    errors = [guess / lo ** (1.0 / 3.0), guess / hi ** (1.0 / 3.0)]  # r at either bound
    steps = 1  # the last step: r - 1 maps to (r - 1)^3 / (2 r^3 + 1), an error below 1e-6 to below 1e-18
    while max(abs(r - 1.0) for r in errors) > 1e-6:
        errors = [r * (r**3 + 2.0) / (2.0 * r**3 + 1.0) for r in errors]
        steps += 1
    y = guess + 0.0 * x  # the guess, shaped like x
    for _ in range(steps):
        y3 = y * y * y
        y = y * (y3 + 2.0 * x) / (2.0 * y3 + x)
    return y
