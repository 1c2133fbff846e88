"""One causal rubber default: every time-domain builder defaults to ``DEFAULT_RUBBER``."""

import inspect

import pytest

import mountctl
from mountctl import vehicle
from mountctl.engine.on_mount import engine_on_mount
from mountctl.mount.blocks import hydraulic_mount, rubber_mount
from mountctl.mount.rubber import DEFAULT_RUBBER, RUBBER_MODELS
from mountctl.powertrain import mount_block_3d, powertrain_block

BUILDERS = {
    "rubber_mount": rubber_mount,
    "hydraulic_mount": hydraulic_mount,
    "quarter_car": vehicle.quarter_car,
    "half_car": vehicle.half_car,
    "full_vehicle": vehicle.full_vehicle,
    "powertrain_block": powertrain_block,
    "mount_block_3d": mount_block_3d,
}


def test_the_default_is_the_causal_ladder():
    assert DEFAULT_RUBBER == "prony" and DEFAULT_RUBBER in RUBBER_MODELS


@pytest.mark.parametrize("name", sorted(BUILDERS))
def test_every_builder_defaults_to_the_causal_default(name):
    assert inspect.signature(BUILDERS[name]).parameters["rubber"].default == DEFAULT_RUBBER


def test_the_public_names_are_the_same_builders():
    assert mountctl.rubber_mount is rubber_mount
    assert mountctl.hydraulic_mount is hydraulic_mount


def test_engine_on_mount_defaults_to_the_causal_default():
    assert inspect.signature(engine_on_mount).parameters["rubber"].default == DEFAULT_RUBBER
