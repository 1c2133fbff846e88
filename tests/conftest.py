import matplotlib

matplotlib.use("Agg")

import pytest

import mountctl


@pytest.fixture
def mount():
    return mountctl.presets.yim2002_mount()


@pytest.fixture
def rubber():
    return mountctl.presets.yim2002_rubber_mount()


@pytest.fixture
def engine():
    return mountctl.presets.yim2002_engine()
