import math

import control as ct
import numpy as np
import pytest

import mountctl
from mountctl import hydraulic_mount, rubber_mount
from mountctl.mount import block_matrices


def _engine_block(mass, name="engine"):
    # double integrator with input force f (N); outputs z, v
    return ct.ss(
        [[0, 1], [0, 0]],
        [[0], [1 / mass]],
        np.eye(2),
        0,
        name=name,
        inputs=["f"],
        outputs=["z", "v"],
        states=["z", "v"],
    )


def _engine_on_mount(mount_sys, mass=75.0):
    eng = _engine_block(mass)
    return ct.interconnect(
        [eng, mount_sys],
        connections=[
            ["mount.x_top", "engine.z"],
            ["mount.v_top", "engine.v"],
            ["engine.f", "mount.f_top"],  # plus the external f_ext below
        ],
        inplist=["engine.f"],
        inputs=["f_ext"],
        outlist=["engine.z", "mount.f_base"],
        outputs=["z", "f_base"],
        check_unused=False,
    )


def test_engine_on_mount_poles_match_eq9(mount):
    # eta = 0, linear damping c: eq. (9) with C_e = c
    m0 = mountctl.HydraulicMount(**{**mount.__dict__, "eta_rubber": 0.0, "eta_bulge": 0.0})
    c = mountctl.track_damping(m0, "paper")
    block = hydraulic_mount(m0, track="paper")
    sys = ct.interconnect(
        [_engine_block(75.0), block],
        connections=[
            ["mount.x_top", "engine.z"],
            ["mount.v_top", "engine.v"],
            ["engine.f", "mount.f_top"],
        ],
        inplist=["engine.f"],
        outlist=["engine.z"],
        check_unused=False,
    )
    km, kb, me = m0.k_rubber, m0.k_bulge, m0.equivalent_fluid_mass
    M = np.diag([75.0, me])
    C = np.array([[0, 0], [0, c]])
    K = np.array([[km + kb, -kb], [-kb, kb]])
    A = np.block([[np.zeros((2, 2)), np.eye(2)], [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
    expected = np.sort_complex(np.linalg.eigvals(A))
    assert np.allclose(np.sort_complex(ct.poles(sys)), expected, rtol=1e-10)


def test_paper_variant_is_eqs_10_11(mount):
    # rubber="elastic", track="paper": eq. (10)-(11) in track coordinates x_i = (A_c/A_t) x_c
    sys = hydraulic_mount(mount, rubber="elastic", track="paper")
    r = mount.area_ratio
    m, kb, km = mount.track_fluid_mass, mount.k_bulge, mount.k_rubber
    A10 = np.array([[0, 1], [-((1 / r) ** 2) * kb / m, -0.24 / m]])
    T = np.diag([r, r])  # x_i = T x_c
    assert np.allclose(T @ sys.A @ np.linalg.inv(T), A10, rtol=1e-12)
    # B of eq. (10) on (x_en, x_body): columns x_top and x_base
    B10 = np.array([[0, 0], [kb / (r * m), -kb / (r * m)]])
    assert np.allclose(T @ sys.B[:, [0, 2]], B10, rtol=1e-12)
    # eq. (11): f_en = (1/r) K_b x_i - (K_m + K_b)(x_en - x_body)
    i_top = sys.output_labels.index("f_top")
    assert np.allclose(sys.C[i_top] @ np.linalg.inv(T), [kb / r, 0], rtol=1e-12)
    assert np.allclose(sys.D[i_top, [0, 2]], [-(km + kb), km + kb], rtol=1e-12)
    i_base = sys.output_labels.index("f_base")
    assert np.allclose(sys.C[i_base], -sys.C[i_top]) and np.allclose(sys.D[i_base], -sys.D[i_top])


@pytest.mark.parametrize("f_ref", [5.0, 10.0, 30.0])
def test_viscous_block_matches_exact_at_reference(mount, rubber, f_ref):
    w = 2 * math.pi * f_ref
    for params, builder in ((mount, hydraulic_mount), (rubber, rubber_mount)):
        sys = builder(params, reference_frequency=f_ref)
        g = sys(1j * w)
        k_block = (
            g[sys.output_labels.index("f_base"), 0]
            + 1j * w * g[sys.output_labels.index("f_base"), 1]
        )
        k_exact = mountctl.dynamic_stiffness(params, [f_ref]).stiffness[0, 0]
        assert k_block == pytest.approx(k_exact, rel=1e-10)


def test_pressure_sign_and_static_value(mount):
    sys = hydraulic_mount(mount, rubber="elastic", track="open")
    # hold chamber fluid (x_c = 0) and compress by 1 mm: p = K_b * 1e-3 / A_c > 0
    i = sys.output_labels.index("p_chamber")
    x = np.zeros(sys.nstates)
    u = np.zeros(sys.ninputs)
    u[sys.input_labels.index("x_top")] = -1e-3
    p = (sys.C @ x + sys.D @ u)[i]
    assert p == pytest.approx(mount.k_bulge * 1e-3 / mount.chamber_area)
    assert "f_track" in sys.input_labels


def test_transmissibility_viscous_rubber_closed_form(rubber):
    mass, f_ref = 75.0, 10.0
    blk = rubber_mount(rubber, rubber="viscous", reference_frequency=f_ref)
    k, c = rubber.k_rubber, rubber.k_rubber * rubber.eta_rubber / (2 * math.pi * f_ref)
    base = ct.ss([], [], [], np.eye(2), name="base", inputs=["xb", "vb"], outputs=["xb", "vb"])
    sys = ct.interconnect(
        [_engine_block(mass), blk, base],
        connections=[
            ["mount.x_top", "engine.z"],
            ["mount.v_top", "engine.v"],
            ["mount.x_base", "base.xb"],
            ["mount.v_base", "base.vb"],
            ["engine.f", "mount.f_top"],
        ],
        inplist=["base.xb", "base.vb"],
        outlist=["engine.z"],
        check_unused=False,
    )
    for f in (1.0, 8.0, 11.5, 30.0):
        w = 2 * math.pi * f
        g = sys(1j * w)
        t_block = g[0, 0] + 1j * w * g[0, 1]  # x_base = X, v_base = i w X
        t_closed = (k + 1j * c * w) / (k - mass * w**2 + 1j * c * w)
        assert t_block == pytest.approx(t_closed, rel=1e-10)


def test_prony_block_static_deflection_uses_its_dc_stiffness(mount):
    sys = hydraulic_mount(mount, rubber="prony")
    el = mountctl.mount.rubber.causal_rubber(mount.k_rubber, mount.eta_rubber, "prony")
    closed = _engine_on_mount(sys, 75.0)
    z_static = ct.dcgain(closed)[0, 0] * (-75 * 9.81)
    assert z_static == pytest.approx(-75 * 9.81 / el.static_stiffness, rel=1e-8)
    assert el.static_stiffness < mount.k_rubber  # the documented Kramers-Kronig rise


def test_rename_and_errors(mount, rubber):
    sys = hydraulic_mount(mount, name="front", rename={"x_top": "z_engine"})
    assert sys.name == "front" and "z_engine" in sys.input_labels
    with pytest.raises(ValueError, match="unknown signal"):
        hydraulic_mount(mount, rename={"nope": "x"})
    with pytest.raises(ValueError, match="HydraulicMount"):
        hydraulic_mount(rubber)
    with pytest.raises(ValueError, match="RubberMount"):
        rubber_mount("rubber")
    with pytest.raises(ValueError, match="rubber model"):
        rubber_mount(rubber, rubber="maxwell")
    with pytest.raises(ValueError, match="reference_frequency"):
        rubber_mount(rubber, reference_frequency=-1.0)
    with pytest.raises(ValueError, match="track damping"):
        hydraulic_mount(mount, track=-5.0)


@pytest.mark.parametrize("method", ["harmonic_balance", "small_amplitude", "paper"])
def test_the_matrices_take_a_resolved_damping_and_name_the_resolver(method):
    from_preset = mountctl.presets.yim2002_mount()
    with pytest.raises(ValueError, match=r"got '" + method + r"'.*linear_track"):
        block_matrices.hydraulic_matrices(from_preset, track=method)


def test_the_port_block_interconnects_without_unused_outputs():
    m = mountctl.presets.yim2002_mount()
    ports = mountctl.mount.port_block(hydraulic_mount(m))
    mass = ct.ss([[0, 1], [0, 0]], [[0], [1 / 75.0]], [[1, 0], [0, 1]], [[0], [0]],
                 inputs=["f"], outputs=["x", "v"], name="engine")  # fmt: skip
    connections = [["mount.x_top", "engine.x"], ["mount.v_top", "engine.v"]]
    connections.append(["engine.f", "mount.f_top"])
    # the engine on the mount, the base shaken; warnings are errors in the suite, so this also
    # checks that no chamber output is left unconnected
    sys = ct.interconnect(
        [ports, mass],
        connections=connections,
        inplist=["mount.x_base", "mount.v_base"],
        inputs=["x_base", "v_base"],
        outlist=["engine.x", "mount.f_base"],
        outputs=["x_engine", "f_base"],
    )
    s = 2j * np.pi * np.array([5.0, 12.0, 40.0])
    # X_engine / X_base with v_base = s x_base, against the package's own T(s)
    t = mountctl.transmissibility_tf(m, 75.0)
    got = np.array([sys(x)[0, 0] + x * sys(x)[0, 1] for x in s])
    assert np.allclose(got, [t(x) for x in s], rtol=1e-9)


def test_the_port_block_needs_closed_channels():
    with pytest.raises(ValueError, match="close its nonlinear channels"):
        mountctl.mount.port_block(hydraulic_mount(mountctl.presets.yim2002_mount(), track="open"))


def test_the_bode_phase_of_k_is_the_loss_angle():
    m = mountctl.presets.yim2002_mount()
    f = np.logspace(0, 2, 40)
    axs = mountctl.mount.stiffness_bode_plot(mountctl.stiffness_tf(m), f)
    res = mountctl.dynamic_stiffness(m, f, rubber="prony")
    mag, phase = (ax.get_lines()[0].get_ydata() for ax in axs)
    assert np.allclose(mag, np.abs(res.stiffness[0]) / 1e3, rtol=1e-6)
    assert np.allclose(phase, res.loss_angle[0], atol=1e-5)
    assert 0 < phase.min() and phase.max() < 90  # not -356..-285 deg as bode_plot unwraps it
