"""Large grids run in bounded memory (the harmonic balance works through them in chunks).

Each map runs in a fresh interpreter; its peak resident memory above the imported package
(``ru_maxrss`` after the map minus after the imports) must stay within the budget. Slow: the
maps take 30 s (10 x 2000: +165 MB measured) and 70 s (30 x 4000).
"""

import json
import subprocess
import sys
import textwrap

import pytest

SCRIPT = textwrap.dedent(
    """
    import json, resource, sys
    import numpy as np
    import mountctl
    from mountctl import presets

    n_amp, n_freq, h = map(int, sys.argv[1:4])
    m = presets.yim2002_mount()
    mountctl.dynamic_stiffness(m, [10.0], 1e-3, h)  # imports and solver set-up
    base = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    res = mountctl.dynamic_stiffness(
        m, np.linspace(1.0, 50.0, n_freq), np.geomspace(1e-4, 2e-3, n_amp), h
    )
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    k = np.asarray(res.complex)
    print(json.dumps({"extra_mb": (peak - base) / 1024, "shape": list(k.shape),
                      "finite": bool(np.all(np.isfinite(k)))}))
    """
)


def _map(n_amp, n_freq, h):
    r = subprocess.run(
        [sys.executable, "-c", SCRIPT, str(n_amp), str(n_freq), str(h)],
        capture_output=True,
        text=True,
        timeout=1800,
    )
    assert r.returncode == 0, r.stderr[-3000:]
    return json.loads(r.stdout.strip().splitlines()[-1])


@pytest.mark.slow
def test_a_10_by_2000_map_at_h7_peaks_below_500_mb():
    out = _map(10, 2000, 7)
    assert out["finite"] and out["shape"] == [10, 2000]
    assert out["extra_mb"] <= 500, out


@pytest.mark.slow
def test_a_30_by_4000_map_at_h7_runs():
    # measured: 71 s, +1.05 GB; again (/usr/bin/time -v, machine loaded): 135 s wall, 69 s
    # CPU, +182 MB over the set-up, peak resident set 378 MB
    out = _map(30, 4000, 7)
    assert out["finite"] and out["shape"] == [30, 4000]
    assert out["extra_mb"] <= 2000, out
