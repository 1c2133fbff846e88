"""Undamped modes of the powertrain on its mounts, energy decoupling, torque roll axis.

With frequency-independent mounts the modes solve ``K phi = omega^2 M phi`` once, K the static
stiffness. A hydraulic mount's axial stiffness depends on frequency (and amplitude), so each
mode k is iterated to consistency: its frequency f_k must be the k-th eigenfrequency of
``(Re K(f_k), M)``, the mounts' storage stiffness evaluated *at the mode's own frequency* (and,
with ``amplitude``, at each mount's own deflection amplitude in that mode). The fixed point is
found by a safeguarded secant iteration on ``h(f) = g(f) - f``, g(f) the frequency of the mode
tracked (by mass-weighted MAC) from the static-stiffness mode. With an ``amplitude`` the
unknowns are the frequency and each hydraulic mount's share of the modal amplitude (its axial
deflection in the mode over the largest), solved from the linear consistent mode by MINPACK's
hybrid method, each mount's stiffness coming from the harmonic balance
(:func:`mountctl.dynamic_stiffness` with ``amplitude``).

Near the fluid resonance of a lightly damped track the consistency equation can have more than
one root: the powertrain mode and the fluid column form a coupled pair, both of which the LTI
block (:func:`mountctl.powertrain.powertrain_block`) shows as poles. The iteration returns the
root it reaches from the static-stiffness mode; with no damping every root is an undamped pole
of that block (a tested property). The amplitude-dependent stiffness (turbulent track losses)
damps the fluid resonance and in practice leaves one root.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.linalg import eigh
from scipy.optimize import brentq, root

from .._validate import positive
from .geometry import skew
from .model import Powertrain
from .results import ModesResult
from .stiffness import mount_stiffness, stiffness_matrix

__all__ = ["ModesResult", "elastic_centre", "modes", "torque_roll_axis"]


def torque_roll_axis(powertrain: Powertrain) -> np.ndarray:
    """Unit direction of the torque roll axis J^-1 e_crank, oriented along the crank axis.

    The axis (through the CG) about which the free body starts to rotate under a torque
    about the crankshaft.

    .. math:: \\hat a_{TRA} = J^{-1} \\hat e_c / \\lVert J^{-1} \\hat e_c \\rVert

    Parameters
    ----------
    powertrain : Powertrain
        Its inertia tensor and crank axis.

    Returns
    -------
    ndarray (3,)
        Unit vector, positive component along the crank axis.
    """
    a = np.linalg.solve(powertrain.inertia, powertrain.crank_axis)
    a /= np.linalg.norm(a)
    return a if a @ np.asarray(powertrain.crank_axis) >= 0 else -a


def elastic_centre(powertrain: Powertrain, freq=None) -> np.ndarray:
    """The elastic centre: the point e (m, from the CG) of least stiffness coupling.

    Referred to a point e, the translation-rotation block of the stiffness matrix is
    ``K_tr(e) = K_tr(0) + K_tt [e]_x``; e minimizes its Frobenius norm (least squares). For a
    layout that has an exact elastic centre (a force there only translates, a couple only
    rotates) the coupling vanishes there.

    Parameters
    ----------
    powertrain : Powertrain
        The powertrain on its mounts.
    freq : float, optional
        Hz: use the storage stiffness at that frequency (static by default).

    Returns
    -------
    ndarray (3,)
        m, from the CG (powertrain axes).
    """
    k = np.real(stiffness_matrix(powertrain, freq))
    ktt, ktr = k[:3, :3], k[:3, 3:]
    basis = [np.array(v, dtype=float) for v in np.eye(3)]
    a = np.column_stack([(ktt @ skew(b)).ravel() for b in basis])
    e, *_ = np.linalg.lstsq(a, -ktr.ravel(), rcond=None)
    return e


def _normalize(phi: np.ndarray, m: np.ndarray) -> np.ndarray:
    phi = phi / math.sqrt(float(phi @ m @ phi))
    j = int(np.argmax(np.abs(phi)))
    return phi if phi[j] >= 0 else -phi


def _energy(phi: np.ndarray, m: np.ndarray) -> np.ndarray:
    return phi * (m @ phi) / float(phi @ m @ phi)


def modes(
    powertrain: Powertrain,
    *,
    amplitude: float | None = None,
    harmonics: int = 1,
    track="small_amplitude",
    tol: float = 1e-9,
    max_iter: int = 60,
    scan: bool = True,
) -> ModesResult:
    """Undamped modes of the powertrain, each consistent with its mounts' dynamic stiffness.

    Parameters
    ----------
    powertrain : Powertrain
        The powertrain on its mounts.
    amplitude : float, optional
        Modal amplitude, m: the largest axial deflection amplitude of any frequency-dependent
        mount in the mode. Each such mount is evaluated at its own deflection in the mode
        (proportional to its modal deflection, at least 1e-3 of ``amplitude``) by the
        harmonic balance (:func:`mountctl.dynamic_stiffness` with ``amplitude``). ``None``:
        the linear (small-amplitude) dynamic stiffness.
    harmonics : int
        Harmonics of the harmonic balance (with ``amplitude``).
    track : str or float
        Linear track damping for the linear hydraulic stiffness (default: the laminar
        small-amplitude limit, the same as :func:`mountctl.dynamic_stiffness`).
    tol : float
        Relative frequency tolerance of the consistency iteration.
    max_iter : int
        Iterations per mode before giving up.
    scan : bool
        Also scan 0.3-3 times each static-stiffness frequency for the other consistent
        roots (``ModesResult.alternatives``; linear stiffness only).

    Returns
    -------
    ModesResult

    Raises
    ------
    RuntimeError
        If a mode's consistency iteration does not converge.
    """
    if not isinstance(powertrain, Powertrain):
        raise ValueError(f"powertrain must be a Powertrain, got {powertrain!r}")
    if amplitude is not None:
        amplitude = positive("amplitude", amplitude)
    m = powertrain.mass_matrix()
    k0 = stiffness_matrix(powertrain)
    lam, vec = eigh(k0, m)
    f0 = np.sqrt(lam) / (2 * math.pi)
    freqs, shapes, stiff, iters = f0.copy(), vec.copy(), np.repeat(k0[None], 6, axis=0), []
    alternatives = [()] * 6
    if powertrain.frequency_dependent:
        solve = _consistent_mode if amplitude is None else _consistent_mode_amplitude
        for k in range(6):
            fk, phi, kk, n = solve(
                powertrain, m, f0[k], vec[:, k], amplitude, harmonics, track, tol, max_iter, k
            )
            freqs[k], shapes[:, k], stiff[k] = fk, phi, kk
            iters.append(n)
        if amplitude is None and scan:
            roots = _scan_roots(powertrain, m, f0, vec, track)
            alternatives = [
                tuple(r for r in roots[k] if abs(r - freqs[k]) > 1e-6 * freqs[k]) for k in range(6)
            ]
    else:
        iters = [0] * 6
    order = np.argsort(freqs)
    alternatives = tuple(alternatives[i] for i in order)
    freqs, shapes, stiff = freqs[order], shapes[:, order], stiff[order]
    iters = np.asarray(iters)[order]
    shapes = np.column_stack([_normalize(shapes[:, k], m) for k in range(6)])
    energy = np.column_stack([_energy(shapes[:, k], m) for k in range(6)])
    return ModesResult(
        powertrain=powertrain,
        frequencies=freqs,
        shapes=shapes,
        energy=energy,
        stiffness=stiff,
        iterations=iters,
        amplitude=amplitude,
        torque_roll_axis=torque_roll_axis(powertrain),
        elastic_centre=elastic_centre(powertrain),
        alternatives=alternatives,
    )


def _axial_fractions(powertrain, phi, dep):
    """Axial deflection of each frequency-dependent mount in ``phi`` over the largest."""
    w = np.array([abs((mt.transform @ phi)[2]) for mt in powertrain.mounts])[dep]
    return w / w.max() if w.max() > 0 else np.ones_like(w)


def _consistent_mode_amplitude(pt, m, f0, phi0, amplitude, harmonics, track, tol, max_iter, i):
    """Mode i consistent with frequency- and amplitude-dependent stiffness.

    Unknowns x = (f / f_lin, rho): the frequency and the axial deflection of each hydraulic
    mount relative to the largest. The map x -> (frequency, rho) of the eigenmode of
    Re K(f, A rho) tracked by MAC with the linear consistent mode (f_lin, from
    :func:`_consistent_mode`) is solved for its fixed point with MINPACK's hybrid method,
    started there (under plain iteration the per-mount amplitudes drift slowly). Returns
    (f, phi, K, evaluations).
    """
    # start from (and track by MAC against) the linear consistent mode
    f_lin, phi_ref, _, n_lin = _consistent_mode(
        pt, m, f0, phi0, None, harmonics, track, tol, max_iter, i
    )
    dep = np.array([mt.frequency_dependent for mt in pt.mounts])
    floor = 1e-3
    state = {"n": n_lin}

    def evaluate(x):
        f = f_lin * float(x[0])
        if not f > 0:
            raise RuntimeError(f"mode {i + 1}: the iteration left f > 0 (f = {f!r} Hz)")
        rho = np.clip(x[1:], floor, 1.0)
        amps = [None] * len(pt.mounts)
        for j, r in zip(np.flatnonzero(dep), rho, strict=True):
            amps[j] = amplitude * float(r)
        kk = stiffness_matrix(pt, f, amplitude=amps, harmonics=harmonics, track=track).real
        lam, vec = eigh(kk, m)
        if lam[0] <= 0:
            raise RuntimeError(
                f"mode {i + 1}: the storage stiffness at {f:.4g} Hz is not positive definite"
            )
        j = int(np.argmax(np.abs(vec.T @ m @ phi_ref)))
        state["n"] += 1
        return math.sqrt(lam[j]) / (2 * math.pi), vec[:, j], kk

    def residual(x):
        fk, phi, _ = evaluate(x)
        return np.concatenate([[fk / f_lin - x[0]], _axial_fractions(pt, phi, dep) - x[1:]])

    x0 = np.concatenate([[1.0], _axial_fractions(pt, phi_ref, dep)])
    sol = root(residual, x0, method="hybr", options={"xtol": tol, "maxfev": 20 * max_iter})
    res = residual(sol.x)
    if not np.all(np.isfinite(res)) or np.abs(res).max() > max(1e3 * tol, 1e-8):
        raise RuntimeError(
            f"mode {i + 1}: the frequency and amplitudes did not converge to consistency with "
            f"the mounts' dynamic stiffness (residual {np.abs(res).max():.3g}, "
            f"{sol.message}); start f0 = {f0:.6g} Hz"
        )
    fk, phi, kk = evaluate(sol.x)
    return fk, phi, kk, state["n"]


def _consistent_mode(pt, m, f0, phi0, amplitude, harmonics, track, tol, max_iter, index):
    """Secant iteration on h(f) = g(f) - f for one mode (linear stiffness).

    Returns (f, phi, K, evaluations); ``amplitude`` and ``harmonics`` are unused (the
    signature is shared with :func:`_consistent_mode_amplitude`).
    """
    ref = phi0.copy()

    def g(f):
        nonlocal ref
        kk = stiffness_matrix(pt, f, track=track).real
        lam, vec = eigh(kk, m)
        if lam[0] <= 0:
            raise RuntimeError(
                f"mode {index + 1}: the storage stiffness at {f:.4g} Hz is not positive "
                "definite (a mount's dynamic stiffness has a negative real part there)"
            )
        j = int(np.argmax(np.abs(vec.T @ m @ ref)))
        ref = vec[:, j]
        return math.sqrt(lam[j]) / (2 * math.pi), vec[:, j], kk

    fa = f0
    ga, phi, kk = g(fa)
    ha = ga - fa
    n = 1
    if abs(ha) <= tol * fa:
        return ga, phi, kk, n
    fb = ga
    while n < max_iter:
        gb, phi, kk = g(fb)
        n += 1
        hb = gb - fb
        if abs(hb) <= tol * fb:
            return fb, phi, kk, n
        step = hb * (fb - fa) / (hb - ha) if hb != ha else math.inf
        fc = fb - step
        if not math.isfinite(fc) or not (0.25 * fb < fc < 4.0 * fb):
            fc = fb + 0.5 * hb  # relaxed fixed point
        fa, ha, fb = fb, hb, fc
    raise RuntimeError(
        f"mode {index + 1}: the frequency did not converge to consistency with the mounts' "
        f"dynamic stiffness in {max_iter} iterations (last {fb:.6g} Hz, residual "
        f"{hb:.3g} Hz); start f0 = {f0:.6g} Hz"
    )


def _scan_roots(pt, m, f0, vec, track, n_grid: int = 400):
    """All roots of h_k(f) = g_k(f) - f on 0.3-3 f0_k (linear stiffness), per mode k."""
    grid = np.geomspace(0.3 * f0.min(), 3.0 * f0.max(), n_grid)
    local = [mount_stiffness(mt, grid, track=track).real for mt in pt.mounts]
    trans = [mt.transform for mt in pt.mounts]

    def eig(kk):
        lam, v = eigh(kk, m)
        return np.sqrt(np.clip(lam, 0.0, None)) / (2 * math.pi), v

    def pick(k, freqs, v):
        return freqs[int(np.argmax(np.abs(v.T @ m @ vec[:, k])))]

    def g(k, f):
        return pick(k, *eig(stiffness_matrix(pt, f, track=track).real))

    # one eigen-solution per grid point, shared by the six modes
    grid_eig = [
        eig(sum(t.T @ (kl[i][:, None] * t) for t, kl in zip(trans, local, strict=True)))
        for i in range(grid.size)
    ]
    roots = []
    for k in range(6):
        lo, hi = 0.3 * f0[k], 3.0 * f0[k]
        sel = np.flatnonzero((grid >= lo) & (grid <= hi))
        h = np.array([pick(k, *grid_eig[i]) - grid[i] for i in sel])
        found = []
        for a, b in zip(range(len(sel) - 1), range(1, len(sel)), strict=True):
            if h[a] == 0 or h[a] * h[b] < 0:
                fa, fb = grid[sel[a]], grid[sel[b]]
                try:
                    r = brentq(lambda f, k=k: g(k, f) - f, fa, fb, xtol=1e-12, rtol=1e-12)
                except ValueError:
                    continue
                if abs(g(k, r) - r) <= 1e-7 * r:  # a true root, not a mode-tracking jump
                    found.append(r)
        roots.append(found)
    return roots
