"""A target's amplitude is checked on construction, and one in mm (1 for 1 mm) warns."""

import warnings

import pytest

from mountctl.design.targets import LossPeakAt, MinPeakLossAngle, StiffnessBelow

BUILD = {
    "LossPeakAt": lambda a: LossPeakAt(10.0, a),
    "MinPeakLossAngle": lambda a: MinPeakLossAngle(40.0, a),
    "StiffnessBelow": lambda a: StiffnessBelow(10.0, a, bound=5e5),
}


@pytest.mark.parametrize("name", BUILD)
@pytest.mark.parametrize("amplitude", [1.0, 2, 0.5])  # m: a mm value typed into an m field
def test_an_amplitude_in_mm_warns_naming_target_field_and_unit(name, amplitude):
    with pytest.warns(UserWarning) as got:
        target = BUILD[name](amplitude)
    (w,) = got
    text = str(w.message)
    assert text.startswith(f"{name}: amplitude = {float(amplitude)!r} m is outside"), text
    assert f"it looks like mm ({float(amplitude)!r} mm = {amplitude * 1e-3:g} m)" in text
    assert w.filename == __file__  # the line that built the target
    assert target.amplitude == amplitude  # kept as given: a hint, not a conversion


@pytest.mark.parametrize("name", BUILD)
@pytest.mark.parametrize("amplitude", [None, 0, 0.0, 1e-5, 1e-3, 0.005, 0.02])
def test_si_amplitudes_and_the_linear_limit_do_not_warn(name, amplitude):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        BUILD[name](amplitude)


@pytest.mark.parametrize("name", BUILD)
@pytest.mark.parametrize(
    ("amplitude", "words"),
    [(-1e-3, "must be finite and non-negative, got -0.001"), (float("nan"), "finite"),
     ("1 mm", "must be a real number (SI units), got '1 mm'")],
)  # fmt: skip
def test_a_bad_amplitude_is_an_error_naming_target_and_value(name, amplitude, words):
    with pytest.raises(ValueError) as info:
        BUILD[name](amplitude)
    assert str(info.value).startswith(f"{name}: amplitude ") and words in str(info.value)


def test_the_methods_carry_the_shared_parameters_and_their_own_summary():
    for cls in (LossPeakAt, MinPeakLossAngle, StiffnessBelow):
        for method in (cls.constraints, cls.check):
            doc = method.__doc__
            assert "\nParameters\n----------\nmount : HydraulicMount\n" in doc
            assert doc.split("\n")[0].strip() and "\nReturns\n-------\n" in doc
    assert LossPeakAt.constraints.__doc__.startswith("Relative slope (1/Hz, = 0)")
    assert "values, lower, upper : ndarray" in StiffnessBelow.constraints.__doc__
