"""Polach's closed-form creep forces, written once for numpy and for casadi (see :mod:`railsim.ops`).

Sources: O. Polach, "A fast wheel-rail forces calculation computer code", Vehicle System Dynamics 33 (Suppl.) (1999)
728-739 (the method with spin); O. Polach, "Creep forces in simulations of traction vehicles running on adhesion
limit", Wear 258 (2005) 992-1000 (the reduction factors kA, kS and the slip-velocity dependent friction).

With creepages sx = xi, sy = eta, spin psi = phi (1/m), normal force Q = N, friction coefficient f = mu:

    syC = sy + psi a   if |sy + psi a| > |sy|,   else  syC = sy          (spin enlarges the lateral creepage)
    sC  = sqrt(sx^2 + syC^2),   s = sqrt(sx^2 + sy^2),   Cjj = sqrt((C11 sx/s)^2 + (C22 sy/s)^2)
    eps = G pi a b Cjj sC / (4 Q f)                                          (gradient of tangential stress)
    F   = 2 Q f / pi * (kA eps / (1 + (kA eps)^2) + arctan(kS eps))
    Fx  = F sx / sC,   Fy = F sy / sC + FyS
    FyS = -9/16 a Q f KM (1 + 6.3 (1 - exp(-a/b))) psi / sC                  (lateral force due to spin)
    KM  = |epsM| (delta^3/3 - delta^2/2 + 1/6) - sqrt((1 - delta^2)^3) / 3,  delta = (epsM^2 - 1)/(epsM^2 + 1)
    epsM = 8/3 G b sqrt(ab) / (Q f) * C23 sC / (1 + 6.3 (1 - exp(-a/b)))

Polach's forces point along the creepages; railsim returns them with Kalker's sign (forces oppose the creepages,
fx = -G a b C11 xi at small creepage), i.e. ``(-Fx, -Fy)``.  kA = kS = 1 (no reduction) reproduces Kalker's linear
theory at small creepage and tends to mu N at large creepage; Polach (2005) uses kS <= kA <= 1 to fit measured
adhesion curves.  Polach's method gives no spin moment.
"""

from __future__ import annotations

import math

from railsim.ops import NUMPY

# Guards the divisions by the creepage magnitudes at exactly zero creepage and by mu N for a lost contact (the forces
# are then exactly zero, their limits); railsim's assumption, far below any physical value.
_TINY = 1.0e-30


def polach_forces(xi, eta, phi, N, a, b, C11, C22, C23, mu, G, kA=1.0, kS=1.0, *, ops=NUMPY):
    """``(fx, fy)`` by Polach's method with Kalker's signs; arguments in SI units, see the module docstring.

    A pure law: with ``ops=railsim.ops.CASADI`` every argument may be a casadi symbol.
    """
    spin_lat = eta + phi * a
    eta_c = ops.if_else(ops.fabs(spin_lat) > ops.fabs(eta), spin_lat, eta)
    s_c = ops.sqrt(xi * xi + eta_c * eta_c)
    s = ops.sqrt(xi * xi + eta * eta)
    s_c_safe = ops.fmax(s_c, _TINY)
    c_jj = ops.sqrt((C11 * xi) ** 2 + (C22 * eta) ** 2) / ops.fmax(s, _TINY)
    limit = ops.fmax(N * mu, _TINY)  # mu N; the guard keeps a lost contact (N = 0) at zero force, not NaN
    eps = G * math.pi * a * b * c_jj * s_c / (4.0 * limit)
    force = 2.0 * limit / math.pi * (kA * eps / (1.0 + (kA * eps) ** 2) + ops.atan(kS * eps))
    spin_factor = 1.0 + 6.3 * (1.0 - ops.exp(-a / b))
    ab = a * b
    root_ab = ops.sqrt(ab)  # (ab)^1.5 = ab sqrt(ab): a square root, not a call of pow
    eps_m = 8.0 / 3.0 * G * b * root_ab / limit * C23 * s_c / spin_factor
    # With 1 - delta = 2/(1 + epsM^2) and 1 + delta = 2 epsM^2/(1 + epsM^2), Polach's KM simplifies exactly to
    # KM = -(2/3) |epsM| / (1 + epsM^2)^2, and since epsM is proportional to sC, FyS becomes
    # G (ab)^1.5 C23 psi / (1 + epsM^2)^2: the linear-theory spin force times a saturation factor.  This form has no
    # cancellation (the printed one loses all digits for large epsM) and no division by sC; the tests check it
    # against the printed formula.
    f_ys = G * ab * root_ab * C23 * phi / (1.0 + eps_m * eps_m) ** 2
    fx = force * xi / s_c_safe
    fy = force * eta / s_c_safe + f_ys
    return -fx, -fy


def polach_friction(mu0, A, B, slip_velocity, *, ops=NUMPY):
    """Friction falling with slip velocity (Polach 2005): mu = mu0 ((1 - A) exp(-B w) + A).

    mu0: friction coefficient at zero slip velocity; A = mu_inf/mu0 (-); B: decay rate (s/m); slip_velocity w (m/s),
    the magnitude of the slip velocity, w = V sC for a vehicle at speed V.
    """
    return mu0 * ((1.0 - A) * ops.exp(-B * ops.fabs(slip_velocity)) + A)
