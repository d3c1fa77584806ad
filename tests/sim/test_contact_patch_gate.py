"""The gated contact patch of the compiled equations (railsim.sim.equations._patch_law).

Each branch of a wheel's contact table calls its Hertz and creep laws through a CasADi Switch that skips them where
the branch is clear of its rail.  Checked here: clear, every output is exactly zero; in contact, the outputs are the
numpy laws' (railsim.contact.polach, Hunt-Crossley, the patch's kinematics written out again below) to 1e-12,
and the Switch really is in the compiled right-hand side (a call node, not an inlined if-else that evaluates both).
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

from railsim.contact.polach import polach_forces
from railsim.sim.equations import CONTACT_DAMPING, PATCH_INPUTS, PATCH_OUTPUTS, _patch_law

G, MU = 8.0e10, 0.4
K_RANGE = (5.8e10, 2.06e11)  # N/m^1.5: the coach's table range (tests/contact/test_hertz.py)


def _inputs(gap):
    rng = np.random.default_rng(3)
    R = np.linalg.qr(rng.standard_normal((3, 3)))[0]
    R = R if np.linalg.det(R) > 0 else -R
    R = 0.999 * np.eye(3) + 0.001 * R  # near the identity, as a wheelset's attitude
    a = [gap, 0.03, 0.74, 0.46, 1.1e11, 1.2e-3, 0.9e-3, 4.6, 4.1, 1.6, 0.01, 0.02, 0.005, -0.01,
         *R.ravel(), 0.01, 150.0, 0.02, 69.6, 0.05, -0.01, 69.4, 1.0]
    assert len(a) == PATCH_INPUTS
    return np.array(a)


def _reference(a, s):
    """The patch's forces written out in numpy from the same laws (module docstring)."""
    gap, gamma, lat, radius, k, ac, bc, c11, c22, c23, zr, rr, rzr, ryr = a[:14]
    R, omega, v, speed, scale = a[14:23].reshape(3, 3), a[23:26], a[26:29], a[29], a[30]
    sg, cg = math.sin(gamma), math.cos(gamma)
    pen = -gap * cg
    rate = -(zr + lat * rr - rzr) * cg
    N = max(k * pen**1.5 * (1.0 + 1.5 * CONTACT_DAMPING * rate), 0.0)
    n13 = k ** (1.0 / 3.0) * math.sqrt(pen) + 1e-3
    normal, t_lat = np.array([0.0, -s * sg, cg]), np.array([0.0, cg, s * sg])
    arm = R @ np.array([0.0, lat, -radius])
    slip = v + np.cross(omega, arm) - np.array([0.0, ryr, rzr])
    xi, eta, phi = slip[0] / speed + 1e-12, slip @ t_lat / speed, omega @ normal / speed
    fx, fy = polach_forces(xi, eta, phi, N + 1e-3, ac * n13, bc * n13, c11, c22, c23, MU, G)
    fx, fy = scale * fx, scale * fy
    force = N * normal + np.array([fx, 0.0, 0.0]) + fy * t_lat
    return np.concatenate(([N, fx, fy, xi, eta, phi], force, np.cross(arm, force)))


def test_patch_clear_of_the_rail_gives_exact_zeros():
    patch = _patch_law(polach_forces, 1.0, G, MU, K_RANGE, {})
    y = np.array(patch(0, _inputs(1e-4))).ravel()
    assert y.shape == (PATCH_OUTPUTS,)
    assert np.all(y == 0.0)


def test_patch_in_contact_matches_the_numpy_laws():
    for s in (1.0, -1.0):
        patch = _patch_law(polach_forces, s, G, MU, K_RANGE, {})
        a = _inputs(-6e-5)  # 60 um of approach: ~50 kN, a tread contact's
        y = np.array(patch(1, a)).ravel()
        ref = _reference(a, s)
        assert 3e4 < y[0] < 1e5
        np.testing.assert_allclose(y, ref, rtol=1e-12, atol=1e-12 * np.max(np.abs(ref)))


def test_the_compiled_right_hand_side_skips_clear_patches():
    """The Switch survives into the SX right-hand side as call nodes (one per wheel branch)."""
    x = ca.SX.sym("x", 4)
    patch = _patch_law(polach_forces, 1.0, G, MU, K_RANGE, {})
    y = patch(x[0] < 0, ca.vertcat(x[0], *[x[1]] * (PATCH_INPUTS - 1)))
    f = ca.Function("f", [x], [y[0] + y[6]])
    ops = [f.instruction_id(k) for k in range(f.n_instructions())]
    assert ops.count(ca.OP_CALL) == 1
    assert ops.count(ca.OP_ATAN) == 0  # Polach's atan is not in the caller's instructions
