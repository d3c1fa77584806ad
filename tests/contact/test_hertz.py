"""Hertzian normal contact against published tables and closed-form results."""

import math

import numpy as np
import pytest
from scipy.special import ellipe, ellipk

from railsim.contact.hertz import STEEL_E, STEEL_NU, hertz, hertz_coefficients, hertz_constants
from railsim.validation.contact import TIMOSHENKO_GOODIER, curvatures_for_theta, hertz_check, hertz_m_n

E_STAR = STEEL_E / (2.0 * (1.0 - STEEL_NU**2))  # both bodies steel: 1/E* = 2 (1 - nu^2) / E


def _curvatures_for_theta(theta_deg):
    """A, B with cos(theta) = (B - A) / (A + B) (Timoshenko & Goodier's definition of theta), A = 1."""
    c = math.cos(math.radians(theta_deg))
    return 1.0, (1.0 + c) / (1.0 - c)


@pytest.mark.parametrize(
    "theta, m_table, n_table",
    [
        (30.0, 2.731, 0.493),  # also quoted in docs/bibliography.md (Johnson / Timoshenko & Goodier)
        (40.0, 2.136, 0.567),
        (50.0, 1.754, 0.641),
        (60.0, 1.486, 0.717),
        (80.0, 1.128, 0.893),
        (90.0, 1.000, 1.000),  # circular contact: exact
    ],
)
def test_m_n_against_timoshenko_goodier_table(theta, m_table, n_table):
    """Hertz's m, n versus the table in Timoshenko & Goodier, Theory of Elasticity (2nd ed.
    1951), general case of two bodies in contact.

    The table is printed to 3 decimals; tolerance 0.001 (rounding 0.0005 plus as much again for the table's own
    computation, whose errors Cooper, J. Appl. Mech. 36 (1969) 296, documents).
    """
    m, n = hertz_m_n(theta)  # the function of railsim validate's check contact.hertz_m_n, on the same table
    assert (theta, m_table, n_table) in TIMOSHENKO_GOODIER
    assert (m, n) == tuple(hertz_coefficients(*_curvatures_for_theta(theta))[:2])
    assert _curvatures_for_theta(theta) == curvatures_for_theta(theta)
    assert m == pytest.approx(m_table, abs=1e-3)
    assert n == pytest.approx(n_table, abs=1e-3)
    assert hertz_check().passed


@pytest.mark.parametrize("R", [0.1, 0.46, 2.0])
@pytest.mark.parametrize("N", [1.0e3, 8.0e4])
def test_sphere_on_plane_closed_form(R, N):
    """A sphere of radius R on a flat (wheel: R_wx = R_wy = R; rail flat) against Hertz's closed form (Johnson 1985,
    ch. 4): a = (3 N R / (4 E*))^(1/3), p0 = 3 N / (2 pi a^2), delta = a^2 / R.  Relative tolerance 1e-6."""
    h = hertz(N, R, R, math.inf)
    a = (3.0 * N * R / (4.0 * E_STAR)) ** (1.0 / 3.0)
    assert h.a == pytest.approx(a, rel=1e-6)
    assert h.b == pytest.approx(a, rel=1e-6)
    assert h.p0 == pytest.approx(3.0 * N / (2.0 * math.pi * a * a), rel=1e-6)
    assert h.delta == pytest.approx(a * a / R, rel=1e-6)
    assert (h.m, h.n) == pytest.approx((1.0, 1.0), abs=1e-9)


def test_crossed_cylinders_equal_sphere_on_plane():
    """Two equal cylinders crossed at right angles touch like a sphere of the same radius on a flat (Johnson 1985,
    ch. 4): here a cylindrical wheel (flat profile) on a rail head of crown radius R equal to the wheel radius.
    Relative tolerance 1e-6 against a = (3 N R / (4 E*))^(1/3)."""
    R, N = 0.3, 5.0e4
    h = hertz(N, R, math.inf, R)
    assert h.a == pytest.approx((3.0 * N * R / (4.0 * E_STAR)) ** (1.0 / 3.0), rel=1e-6)
    assert h.ratio == pytest.approx(1.0, abs=1e-9)


@pytest.mark.parametrize(
    "wheel_rx, wheel_ry, rail_ry",
    [(0.46, math.inf, 0.3), (0.46, -0.5, 0.3), (0.46, math.inf, 0.08), (0.46, -0.016, 0.013), (0.46, 1.5, math.inf)],
)
def test_solution_satisfies_johnson_ellipse_equations(wheel_rx, wheel_ry, rail_ry):
    """The ellipsoidal pressure p0 sqrt(1 - x^2/a'^2 - y^2/b'^2) displaces the surface of a half-space into a
    quadratic with curvatures (Johnson 1985, ch. 3, pressure on an elliptical region):
    A' = p0 b' (K - E) / (E* e^2 a'^2), B' = p0 b' ((a'/b')^2 E - K) / (E* e^2 a'^2), delta = p0 b' K / E*.
    Solving them backwards must give the input curvatures: relative tolerance 1e-9 (the root find is to ~1e-13)."""
    N = 7.0e4
    h = hertz(N, wheel_rx, wheel_ry, rail_ry)
    major, minor = max(h.a, h.b), min(h.a, h.b)
    e2 = 1.0 - (minor / major) ** 2
    K, E = ellipk(e2), ellipe(e2)
    scale = h.p0 * minor / (E_STAR * e2 * major**2)
    small, large = scale * (K - E), scale * ((major / minor) ** 2 * E - K)
    assert small == pytest.approx(min(h.A, h.B), rel=1e-9)
    assert large == pytest.approx(max(h.A, h.B), rel=1e-9)
    assert h.delta == pytest.approx(h.p0 * minor * K / E_STAR, rel=1e-9)
    assert h.p0 == pytest.approx(3.0 * N / (2.0 * math.pi * h.a * h.b), rel=1e-12)


def test_wheel_on_rail_against_hamrock_brewe_approximation():
    """A 460 mm wheel (flat tread) on a 300 mm crown radius rail head versus the curve-fit formulas of Hamrock &
    Brewe, J. Lubrication Technology 105 (1983) 171-177: a'/b' = 1.0339 (R_y/R_x)^0.6360 and
    E(e) = 1.0003 + 0.5968 R_x/R_y (R_y/R_x = larger/smaller relative curvature), stated accurate to a few per cent.
    Tolerance 3 %; and the major axis along the rolling direction, where the curvature is smaller (A < B)."""
    h = hertz(8.0e4, 0.46, math.inf, 0.3)
    r = h.B / h.A
    assert h.a > h.b
    assert h.ratio == pytest.approx(1.0339 * r**0.6360, rel=0.03)
    e2 = 1.0 - (h.b / h.a) ** 2
    assert ellipe(e2) == pytest.approx(1.0003 + 0.5968 / r, rel=0.03)


def test_major_axis_turns_lateral_when_lateral_curvature_is_smaller():
    """Johnson 1985 ch. 4: the major axis lies along the direction of the smaller relative curvature.  A wheel
    with a large convex profile radius on a flat rail head has B < A, so the patch is wider than long."""
    h = hertz(8.0e4, 0.46, 1.5, math.inf)
    assert h.B < h.A
    assert h.b > h.a


def test_force_approach_law_and_constants():
    """N = k delta^1.5 and a, b proportional to N^(1/3) (Hertz; Johnson 1985 ch. 4);
    hertz_constants reproduces hertz() at three loads (rel 1e-12), and the stiffness dN/d(delta) matches a
    central finite difference of N(delta) (rel 1e-6)."""
    geometry = (0.46, -0.6, 0.3)
    k, a_coef, b_coef = hertz_constants(*geometry)
    for N in (1.0e3, 5.0e4, 1.5e5):
        h = hertz(N, *geometry)
        assert N == pytest.approx(k * h.delta**1.5, rel=1e-12)
        assert h.a == pytest.approx(a_coef * N ** (1.0 / 3.0), rel=1e-12)
        assert h.b == pytest.approx(b_coef * N ** (1.0 / 3.0), rel=1e-12)
        d = 1e-4 * h.delta
        assert h.stiffness == pytest.approx(k * ((h.delta + d) ** 1.5 - (h.delta - d) ** 1.5) / (2 * d), rel=1e-6)


def test_hertz_constants_vectorised_equals_scalar():
    """Array input gives element-wise the scalar results (rel 1e-12)."""
    rx = np.array([0.46, 0.45, 0.47])
    ry = np.array([math.inf, -0.4, 2.0])
    rr = np.array([0.3, 0.3, 0.08])
    k, ac, bc = hertz_constants(rx, ry, rr)
    for i in range(3):
        ks, acs, bcs = hertz_constants(rx[i], ry[i], rr[i])
        assert (k[i], ac[i], bc[i]) == pytest.approx((ks, acs, bcs), rel=1e-12)


@pytest.mark.parametrize(
    "args, words",
    [
        ((8e4, 0.46, -0.25, 0.3), "conformal"),  # concave wheel more curved than the rail: B < 0
        ((8e4, 0.46, -0.300001, 0.3), "conformal"),  # B barely positive: a/b beyond Hertz's validity
        ((8e4, -0.46, math.inf, 0.3), "rolling"),  # A < 0
        ((0.0, 0.46, math.inf, 0.3), "normal force"),
        ((8e4, 0.46, math.inf, math.inf), "conformal"),  # flat on flat: B = 0
    ],
)
def test_invalid_geometry_is_refused(args, words):
    """Geometry outside Hertz's theory raises ValueError with a message that says why."""
    with pytest.raises(ValueError, match=words):
        hertz(*args)


def test_compiled_path_normal_law_matches_hertz_and_casadi():
    """hertz_normal (the pure law for the compiled path) returns hertz()'s N, a, b at its approach (rel 1e-12), zero
    force and size without contact, and the same numbers from casadi.SX as from numpy (rel 1e-12)."""
    import casadi as ca

    from railsim.contact.hertz import hertz_normal
    from railsim.ops import CASADI

    geometry = (0.46, -0.6, 0.3)
    consts = hertz_constants(*geometry)
    h = hertz(6.0e4, *geometry)
    assert hertz_normal(h.delta, *consts) == pytest.approx((6.0e4, h.a, h.b), rel=1e-12)
    assert hertz_normal(-1e-6, *consts) == (0.0, 0.0, 0.0)
    d, k, ac, bc = (ca.SX.sym(n) for n in ("d", "k", "ac", "bc"))
    fn = ca.Function("hz", [d, k, ac, bc], list(hertz_normal(d, k, ac, bc, ops=CASADI)))
    for delta in (h.delta, 0.0, -1e-6, 3e-5):
        assert [float(v) for v in fn(delta, *consts)] == pytest.approx(list(hertz_normal(delta, *consts)), rel=1e-12)


@pytest.mark.parametrize("lo, hi", [(5.8e10, 2.06e11), (1.0e9, 1.0e13), (7.0e10, 7.0e10)])
def test_cube_root_without_pow_is_the_cube_root(lo, hi):
    """cube_root (Halley's iteration from the range's geometric middle, the compiled path's k_hertz^(1/3)) equals
    numpy's correctly rounded cube root to 4 ulps over its whole range, in numpy and in casadi.SX alike, and refuses
    a range that is not positive."""
    import casadi as ca

    from railsim.contact.hertz import cube_root
    from railsim.ops import CASADI

    x = np.geomspace(lo, hi, 20001)
    exact = np.cbrt(x)
    assert np.max(np.abs(cube_root(x, lo, hi) / exact - 1.0)) <= 4 * np.finfo(float).eps
    s = ca.SX.sym("s")
    fn = ca.Function("cbrt", [s], [cube_root(s, lo, hi, ops=CASADI)])
    got = np.asarray(fn.map(x.size)(x)).ravel()
    assert np.max(np.abs(got / exact - 1.0)) <= 4 * np.finfo(float).eps
    with pytest.raises(ValueError, match="0 < lo <= hi"):
        cube_root(1.0, 0.0, 2.0)
