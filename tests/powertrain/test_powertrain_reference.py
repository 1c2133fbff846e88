"""The powertrain after the unification: its numbers against the previous implementation.

The reference values below were computed, before the change, by the previous implementations:
the powertrain's own fixed point on the mounts' amplitudes (Anderson-accelerated, tolerance 1e-8
on the log amplitudes, each mount's stiffness from the single-mount harmonic balance), the
powertrain's spectral crank-train series and the single mount's 4096-sample crank-slider
series. The amplitude-dependent response is now the harmonic balance of the open powertrain
block (``solve_periodic``), the series one analytic crank-slider computation shared by both.
"""

import dataclasses
import math

import numpy as np
import pytest
from scipy.special import binom

import mountctl
from mountctl.engine import (
    yim2002_crank_train,
)
from mountctl.engine.crank_train import crank_train_series
from mountctl.engine.on_mount import shaking_force_harmonics
from mountctl.engine.params import Engine
from mountctl.powertrain import (
    CG_INPUTS,
    CG_OUTPUTS,
    crank_train,
    engine_excitation,
    order_response,
    rigid_body_block,
    stiffness_matrix,
    yim2002_inertia,
    yim2002_powertrain,
)

OLD_RPM = np.array([150.0, 250.0, 400.0, 450.0, 900.0, 3000.0])
OLD_RPM_FIRING = np.array([300.0, 420.0, 1200.0])

OLD_Q = np.array([
    1.1122066603e-05+3.2412072185e-05j, 1.8486329516e-07+3.1234665427e-07j,
    2.4108429256e-05-3.1984287338e-06j, 5.7251431249e-07+1.1941229615e-06j,
    -3.0109791917e-05-1.2134803477e-04j, 8.6916223158e-06+2.5167845901e-05j,
    -6.6499443058e-06-1.5836628169e-05j, 2.5736656997e-06+2.6936647480e-06j,
    7.8889311906e-05-9.5339976961e-05j, -2.2150687482e-05-1.8415762329e-05j,
    -6.5081415037e-05-1.1576813639e-04j, -4.3053691421e-05-2.0058348084e-04j,
    -3.0390967893e-05-6.8685747840e-07j, 1.4978056476e-06-6.1931336120e-06j,
    2.7919543981e-05-3.4430019741e-04j, -3.8802711253e-05+2.2178657010e-04j,
    -1.0732716484e-03+4.4559771766e-05j, -4.4659690064e-04-1.3893646647e-05j,
    -1.3964399232e-05+1.6408913607e-05j, -4.2671581835e-06-1.8593790158e-08j,
    -2.8359584745e-04-2.7698246249e-04j, 2.0183722139e-04-1.1343520189e-05j,
    -6.1334246165e-04+8.1593866090e-04j, -2.5448280987e-04+3.0711770128e-04j,
    -9.5706780216e-08+1.3912396079e-06j, -4.6711666482e-09+4.9246746343e-08j,
    -1.2016133166e-04-2.3864358954e-06j, 4.5944306354e-07-1.0845977704e-05j,
    -5.0340306996e-06+3.0598766146e-04j, -1.8601481429e-06+9.2675866822e-05j,
    -5.1174453877e-09+9.9701800245e-08j, -1.3878457385e-10+2.6106428387e-09j,
    -9.8422303581e-05-1.3174876855e-07j, 1.9623824665e-08-6.6385679613e-06j,
    -2.8581802930e-07+2.5350707123e-04j, -1.0298934802e-07+7.2098596601e-05j,
]).reshape(6, 6)  # fmt: skip

OLD_F = np.array([
    8.8928812810e-01+2.1620592081e+00j, 9.3960850470e-02+3.0592480310e-01j,
    9.5114201729e+00+4.1351213478e+00j, 1.9948438217e-01-2.1384601907e-01j,
    9.3960850470e-02+3.0592480310e-01j, 9.6419278514e+00+4.5029946954e+00j,
    1.3810614333e+00+5.2494092423e+00j, -1.4686983013e-01-5.4248800313e-01j,
    7.6843072740e+00-9.3483786351e+00j, -3.5874764931e+00-1.4043891825e+01j,
    3.9237122931e-01-1.5714066634e+00j, 3.8166971769e+01-1.1747260190e+01j,
    -5.2280128036e-01+4.7700243248e+00j, 3.9237122931e-01-1.5714066634e+00j,
    3.4367121678e+01-1.8371417730e+01j, 8.2577992212e-03-4.9496094176e-01j,
    8.0282393618e-01+4.8044011676e+00j, 3.5806551578e+01-2.8691813094e+01j,
    -4.9162823011e+01-2.1479215024e+00j, -3.8053047799e+00-6.2303460110e+00j,
    1.4159585521e+02-2.1166525310e+02j, -7.7830971521e+00+1.2136185254e+00j,
    -3.8053047799e+00-6.2303460110e+00j, 1.0654932709e+02-1.2411396553e+02j,
    8.9544272874e+00-1.5033887766e-01j, 9.9758494335e+00+2.6808874213e+00j,
    -5.1281362375e+01-2.0791786036e+02j, -2.9411591412e+01+3.3700601361e+01j,
    -8.3207933863e+00+3.4170973995e+00j, -1.2594049909e+02-2.2773929936e+02j,
    -4.3705605217e+00+6.3808789200e+00j, -8.3207933863e+00+3.4170973995e+00j,
    -3.6792699606e+01-2.1706953553e+02j, 5.8729749686e+00-7.2867093759e+00j,
    8.1132662271e+00-6.8713562531e+00j, -2.1070409906e+02-1.0876689961e+02j,
    -7.9222526061e-01+1.1549747642e+01j, -9.9397620885e-02+1.3307404278e+00j,
    -6.1112642589e+01-2.0003076045e+01j, -1.8958749090e-01+2.9580582886e+00j,
    -9.9397620885e-02+1.3307404278e+00j, -6.0551676633e+01-2.4500886215e+01j,
    2.1669642353e-01-3.3857084399e+00j, 1.6145216257e-01-2.2677836730e+00j,
    -6.5527318578e+01+2.5425887905e+01j, -4.7391852488e-01+9.2377041783e+00j,
    -5.1199114772e-02+9.9057802943e-01j, -4.8740889072e+01-1.5346795663e+01j,
    -1.2982362515e-01+2.5474322843e+00j, -5.1199114772e-02+9.9057802943e-01j,
    -4.8526062772e+01-1.8024789590e+01j, 1.4917769635e-01-2.9289805242e+00j,
    9.0070489976e-02-1.7492619504e+00j, -5.1639669544e+01+2.1668811220e+01j,
]).reshape(6, 3, 3)  # fmt: skip

OLD_Q_FIRING = np.array([
    -1.4097285240e-04+5.8575217048e-05j, 7.8895307631e-06-9.8314327201e-06j,
    7.5869731370e-05-1.0003440402e-04j, -1.0946550575e-04+1.6204945048e-04j,
    -2.1050377675e-03+1.0851091268e-03j, -1.4439006458e-03+5.9598695982e-04j,
    3.7933024467e-05+1.2927232774e-04j, -2.4634613582e-05+1.4845661866e-05j,
    -2.6533739487e-04-4.0404977167e-04j, 9.4597492261e-04-6.5386836615e-04j,
    1.8362363715e-03+5.0638228750e-03j, 6.0941728654e-04+2.1047688622e-03j,
    7.1234753932e-07+7.4188578679e-07j, 2.1380442674e-08+2.2845897017e-08j,
    -1.0846033930e-04-1.0403829132e-06j, -8.9614853242e-06-8.6429820213e-06j,
    2.9818336938e-04+2.8030004375e-04j, 8.7411716748e-05+8.2491853228e-05j,
    -2.1730848998e-08+4.4464535568e-08j, -1.6332536849e-09+2.6394102259e-09j,
    9.6520725752e-07+7.8329126119e-08j, 1.3656526366e-07-2.5073287171e-07j,
    -1.7694403013e-06+4.1944925245e-06j, -6.0338018713e-07+1.3927145384e-06j,
    -6.7724350618e-09+1.5703078650e-08j, -2.7219741764e-10+5.8091945113e-10j,
    6.7094387656e-07+1.6067737159e-08j, 4.5814871318e-08-1.1286819124e-07j,
    -1.1274309527e-06+3.0451444407e-06j, -3.4909665775e-07+9.3082644854e-07j,
    -6.0952840802e-10+1.4962434987e-09j, -1.6324184111e-11+3.9742932630e-11j,
    5.3426258325e-07+1.1324337776e-09j, 2.3199188752e-08-6.5694337356e-08j,
    -8.6523332198e-07+2.4728519544e-06j, -2.4724412862e-07+7.0555914220e-07j,
]).reshape(2, 3, 6)  # fmt: skip

OLD_F_FIRING = np.array([
    -1.3516786964e+02+5.3013716002e+01j, -1.3395134954e+01+1.3487321778e+00j,
    1.9425348316e+02-6.3462242006e+01j, 1.5914897826e+00+4.4058251276e+00j,
    -1.3395134954e+01+1.3487321778e+00j, 1.3121848788e+02-1.3211930232e+01j,
    8.3552142596e+00-5.3892613318e+00j, 3.3798259187e+01-1.1430376003e+01j,
    -1.7214362808e+02-1.2182827238e+01j, 6.3770998957e+01+2.3390144976e+02j,
    -1.9800350940e+01+4.0420412030e+01j, -3.5978009591e+02-4.2573051212e+02j,
    1.6983202286e+01+3.5751203140e+01j, -1.9800350940e+01+4.0420412030e+01j,
    8.6083926404e+01-6.1351736882e+02j, -1.4712873305e+01-4.4589760886e+01j,
    -3.2881164273e+00-5.4994553230e+01j, -1.9821276486e+01+3.3579794915e+02j,
    1.0535558053e+01+1.0969461263e+01j, 1.1663588649e+00+1.2212909297e+00j,
    -6.7933932503e+01-1.8575551725e+01j, 2.8065129382e+00+2.9086269177e+00j,
    1.1663588649e+00+1.2212909297e+00j, -7.1324419767e+01-2.2407428196e+01j,
    -3.2180236824e+00-3.3342364947e+00j, -2.0288539539e+00-2.1178907086e+00j,
    -2.7229582885e+01+2.6196818320e+01j, -7.9923237521e-02+1.6351363557e-01j,
    -1.1470914858e-02+2.1760813770e-02j, 6.1100143377e-01-7.6614791662e-02j,
    -1.7467360697e-02+3.7069410473e-02j, -1.1470914858e-02+2.1760813770e-02j,
    6.8145632994e-01-1.8139986448e-01j, 2.0179640369e-02-4.2597990708e-02j,
    1.7138785323e-02-3.4143651018e-02j, 2.8930774451e-01+5.3632255177e-01j,
    -4.8923048258e-02+1.1350225109e-01j, -5.8181769198e-03+1.3226315439e-02j,
    4.1090406879e-01-9.4333348218e-02j, -1.2207843698e-02+2.8741365154e-02j,
    -5.8181769198e-03+1.3226315439e-02j, 4.3396814413e-01-1.3999583109e-01j,
    1.3967702504e-02-3.2887488560e-02j, 9.7407729651e-03-2.2407111965e-02j,
    2.0614009768e-01+3.4622478625e-01j, -3.6130329623e-02+8.8700861491e-02j,
    -3.8938069192e-03+9.5427975226e-03j, 3.1749572462e-01-8.7161850569e-02j,
    -9.9122800668e-03+2.4372185851e-02j, -3.8938069192e-03+9.5427975226e-03j,
    3.2892557099e-01-1.1298442627e-01j, 1.1391577161e-02-2.8013218364e-02j,
    6.8596015798e-03-1.6826252194e-02j, 1.6308694208e-01+2.6452391559e-01j,
]).reshape(2, 3, 3, 3)  # fmt: skip

OLD_SERIES_FORCE = np.array([
    8.7071333709390797e-02-2.3290017917704242e-17j,
    -1.8720825916892577e-03-2.4772494981988719e-16j,
    4.5283489496266024e-05-5.8296195561829967e-17j,
    -1.0818442835153931e-06+3.2235796104987513e-15j,
    2.5442082298409479e-08+1.6615560404550150e-16j,
    -5.9080763074523280e-10+7.7584703328083692e-16j,
]).reshape(6,)  # fmt: skip

OLD_SERIES_TORQUE = np.array([
    -3.4826535411037403e-18-6.9560236207892780e-03j,
    -4.3297911885704660e-18-2.6906134433395405e-04j,
    7.4881171917340563e-18+8.6779566738077641e-06j,
    6.5191834905804333e-18-2.4878897154748268e-07j,
    9.8959710315519501e-18+6.6867648230579210e-09j,
    -2.4070229115160827e-17-1.7253304938682069e-10j,
]).reshape(6,)  # fmt: skip

OLD_SHAKING_600RPM = np.array([
    3.4414269923721525e+02-1.2351542842024320e-13j,
    -7.3992613740051354e+00+2.7908038547882536e-15j,
    1.7897948317252618e-01+7.9928266367889432e-15j,
    -4.2759057045188911e-03+1.3708840038302883e-15j,
    1.0055787210311252e-04+1.1213862822989712e-14j,
    -2.3351304890648516e-06-2.7424463475567882e-15j,
]).reshape(6,)  # fmt: skip


def _rel(new, old, axis):
    """Largest error per speed relative to the largest entry at that speed."""
    return np.abs(new - old).max(axis=axis) / np.abs(old).max(axis=axis)


def test_amplitude_dependent_response_matches_the_previous_fixed_point():
    # two solution methods of the same one-term balance: they agree to the old iteration's
    # accuracy (1e-8 on the amplitudes, amplified near the mounts' resonance; measured
    # 4.7e-8 at 250 rpm) plus its spline-interpolated describing function
    pt = yim2002_powertrain()
    res = order_response(pt, OLD_RPM, engine_excitation(pt, orders=(2,)), amplitude_dependent=True)
    assert _rel(res.displacement[0], OLD_Q, 1).max() < 2e-7
    assert _rel(res.mount_force[0].reshape(6, -1), OLD_F.reshape(6, -1), 1).max() < 2e-7
    assert res.solutions[0].residual.max() < 1e-8


def test_amplitude_dependent_response_with_a_firing_torque_matches_the_previous_one():
    # the constant (firing) load enters the plant through a second set of CG inputs
    pt = yim2002_powertrain()
    exc = engine_excitation(pt, orders=(2, 4), crank_position=(0.05, 0.0, -0.1),
                            firing_torque=50.0)  # fmt: skip
    res = order_response(pt, OLD_RPM_FIRING, exc, amplitude_dependent=True)
    assert _rel(res.displacement, OLD_Q_FIRING, 2).max() < 2e-7
    f, f_old = res.mount_force.reshape(2, 3, -1), OLD_F_FIRING.reshape(2, 3, -1)
    assert _rel(f, f_old, 2).max() < 2e-7


def _piston_cos_series(lam, j, terms=80):
    """Coefficient of cos 2j theta in sqrt(1 - lam^2 sin^2 theta), from the binomial series
    and sin^2n = 4^-n [C(2n, n) + 2 sum_j (-1)^j C(2n, n - j) cos 2j theta]."""
    n = np.arange(j, terms)
    return float(np.sum(binom(0.5, n) * (-(lam**2)) ** n * 2 / 4.0**n * (-1) ** j
                        * binom(2 * n, n - j)))  # fmt: skip


def test_crank_slider_series_closed_forms_and_previous_values():
    eng = mountctl.presets.yim2002_engine()
    lam, r, mp = eng.rod_ratio, eng.crank_radius, eng.reciprocating_mass
    s = crank_train_series(eng)
    # orders 2j: F = -4 M_p x'' with x = R cos + L sum c_j cos 2j theta (odd orders cancel)
    for j in range(1, 7):
        exact = 4 * mp * eng.rod_length * (2 * j) ** 2 * _piston_cos_series(lam, j)
        assert s.coefficient(2 * j) == pytest.approx(exact, rel=1e-12, abs=1e-15)
    # the series of the module docstring: A_2 = lambda + lambda^3/4 + 15 lambda^5/128 + ...
    a2 = s.coefficient(2).real / (4 * mp * r)
    assert a2 == pytest.approx(lam + lam**3 / 4 + 15 * lam**5 / 128, abs=2 * lam**7)
    a4 = s.coefficient(4).real / (4 * mp * r)
    assert a4 == pytest.approx(-(lam**3 / 4 + 3 * lam**5 / 16), abs=2 * lam**7)
    # the single mount's harmonics are the same series, as before
    w2 = (2 * math.pi * np.array([600.0, 1500.0, 3000.0]) / 60) ** 2
    shake = shaking_force_harmonics(eng, [600.0, 1500.0, 3000.0], 6, "exact")
    scale = np.abs(OLD_SHAKING_600RPM).max()
    np.testing.assert_allclose(shake[0, 1:], OLD_SHAKING_600RPM, rtol=1e-8, atol=1e-12 * scale)
    np.testing.assert_allclose(shake[:, 1:] / w2[:, None], np.tile(shake[0, 1:] / w2[0], (3, 1)),
                               rtol=1e-13)  # fmt: skip
    assert np.abs(shake[:, 0]).max() == 0.0
    # and the powertrain's crank train (with the rod) against its previous spectral series
    ct = crank_train_series(yim2002_crank_train())
    for new, old in ((ct.force, OLD_SERIES_FORCE), (ct.torque, OLD_SERIES_TORQUE)):
        np.testing.assert_allclose(new[1:12:2], old, rtol=1e-6, atol=1e-12 * np.abs(old).max())
        np.testing.assert_allclose(new[1:8:2], old[:4], rtol=1e-8)


def test_one_engine_class():
    table3 = Engine(75.0, 1.67, 0.0445, 0.155)
    assert table3.piston_mass == 1.67 and table3.rod_mass == 0.0 and table3.cylinders == 4
    assert dataclasses.replace(table3, reciprocating_mass=2.0).piston_mass == 2.0
    ct = yim2002_crank_train()
    assert isinstance(ct, Engine) and ct is not None and ct.mass is None
    assert yim2002_powertrain().crank_train == ct
    assert mountctl.presets.yim2002_crank_train() == ct
    # the shaking force does not see the rod's detail: M_p times the piston's acceleration
    lumped = Engine(None, ct.reciprocating_mass, ct.crank_radius, ct.rod_length)
    np.testing.assert_allclose(crank_train_series(ct).force, crank_train_series(lumped).force,
                               rtol=1e-12, atol=1e-15)  # fmt: skip


def test_crank_train_builds_the_table4_engine():
    ct = crank_train(1.34, 1.13, 0.00349, 0.045, 0.11, 0.0445, 0.155)
    assert ct == yim2002_crank_train()
    # M_p = piston + rod mass x (big-end distance / rod length)
    assert ct.reciprocating_mass == pytest.approx(1.34 + 1.13 * 0.045 / 0.155, rel=1e-12)
    with pytest.raises(ValueError, match="must equal rod_length"):
        crank_train(1.34, 1.13, 0.00349, 0.045, 0.12, 0.0445, 0.155)


def test_the_static_stiffness_matrix_is_the_dynamic_one_at_zero_frequency():
    pt = yim2002_powertrain()
    np.testing.assert_array_equal(pt.stiffness_matrix(), stiffness_matrix(pt))


def test_rigid_body_block_speaks_the_rigid_body_vocabulary():
    body = rigid_body_block(225.0, yim2002_inertia(), {"engine": (0.1, -0.4, 0.2)})
    vehicle = mountctl.bodies.rigid_body(1000.0, [400.0, 1500.0], ["z", "roll", "pitch"],
                                         {"fl": np.eye(3)}, directions="xyz")  # fmt: skip
    assert CG_OUTPUTS[6:8] == ["dx", "dy"] and CG_OUTPUTS[12:14] == ["ddx", "ddy"]
    for sys, coords in ((body, ["x", "rz"]), (vehicle, ["z", "pitch"])):
        for q in coords:
            assert {q, f"d{q}", f"dd{q}"} <= set(sys.output_labels)
    for sys, p in ((body, "engine"), (vehicle, "fl")):
        for kind in ("", "v", "a"):
            assert {f"{kind}{a}_{p}" for a in "xyz"} <= set(sys.output_labels)
        assert {f"f{a}_{p}" for a in "xyz"} <= set(sys.input_labels)
    assert body.input_labels[-7:] == [*CG_INPUTS, "g"]
    # gravity accelerates the free body straight down
    d = body.D[:, body.input_labels.index("g")]
    acc = [body.output_labels.index(f"dd{q}") for q in ("x", "y", "z", "rx", "ry", "rz")]
    np.testing.assert_allclose(d[acc], [0, 0, -1, 0, 0, 0], atol=1e-15)


def test_one_rpm_validator():
    pt = yim2002_powertrain("rubber")
    eng = mountctl.presets.yim2002_engine()
    calls = [
        lambda: order_response(pt, [-1.0]),
        lambda: engine_excitation(pt).load([float("nan")]),
        lambda: eng.shaking_force_amplitude(-1),
        lambda: shaking_force_harmonics(eng, [0.0], 1),
    ]
    for call in calls:
        with pytest.raises(ValueError, match=r"rpm\[0\] = .* rev/min is not a finite"):
            call()
    assert eng.shaking_force_amplitude(0.0) == 0.0
    assert np.shape(eng.shaking_force_amplitude([[1000.0, 2000.0]])) == (1, 2)
