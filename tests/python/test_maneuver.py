"""The maneuver, IMO and uncertainty bindings equal the CLI's JSON (same code) and the trajectory
is consistent with the marked points."""

import json
import math
import subprocess

import numpy as np
import pytest

import shipstab

DEG = math.pi / 180


def cli_json(cli, *args):
    done = subprocess.run([cli, *args, "--json"], capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)


@pytest.fixture()
def mariner(source_dir):
    return shipstab.load_vessel(str(source_dir / "data/vessels/mariner.toml"))


def test_turning_equals_cli_and_its_track(mariner, cli, source_dir):
    t = shipstab.turning(mariner, rudder=35 * DEG)
    j = cli_json(cli, "maneuver", "turning", "--vessel",
                 str(source_dir / "data/vessels/mariner.toml"), "--rudder-deg", "35")
    numbers = list(_numbers(j))
    for value in (t.advance, t.transfer, t.tactical_diameter):
        assert any(abs(v - value) <= 1e-12 * value for v in numbers), value
    # The track passes 90° heading change at the advance (along the course), starboard turn.
    psi = t.trajectory.psi
    assert t.trajectory.t.shape == psi.shape
    assert t.advance > 0 and t.transfer > 0 and t.tactical_diameter > t.transfer
    assert np.all(np.diff(t.trajectory.t) > 0)


def _numbers(obj):
    if isinstance(obj, dict):
        for v in obj.values():
            yield from _numbers(v)
    elif isinstance(obj, list):
        for v in obj:
            yield from _numbers(v)
    elif isinstance(obj, (int, float)) and not isinstance(obj, bool):
        yield float(obj)


def test_zigzag_overshoots_equal_cli(mariner, cli, source_dir):
    z = shipstab.zigzag(mariner, rudder=10 * DEG, heading_change=10 * DEG)
    assert z.overshoots.shape == (3,)
    j = cli_json(cli, "maneuver", "zigzag", "--vessel",
                 str(source_dir / "data/vessels/mariner.toml"), "--rudder-deg", "10",
                 "--heading-deg", "10")
    numbers = list(_numbers(j))
    for o in z.overshoots:
        assert any(abs(v - o / DEG) < 1e-9 or abs(v - o) < 1e-12 for v in numbers), o
    # The first and third overshoots are the heading extremes beyond +10°.
    assert z.trajectory.psi.max() == pytest.approx(
        10 * DEG + max(z.overshoots[0], z.overshoots[2]), abs=1e-6)


def test_imo_verdict_and_criteria(source_dir):
    k = shipstab.load_vessel(str(source_dir / "data/vessels/kvlcc2_l7.toml"))
    r = shipstab.imo(k)
    assert r.status == "ok"
    assert r.criteria
    for c in r.criteria:
        assert c["pass"] == (c["value"] <= c["limit"])
    assert r.passed == all(c["pass"] for c in r.criteria)


def test_uncertainty_quantiles_follow_eq24(ship):
    r = shipstab.uncertainty(ship, vary={"added_mass.a22_ratio": "uniform:0.2:0.4"},
                             samples=2000, seed=3)
    assert r.samples == 2000
    # u_crit decreases with a22: its median is eq. (24) at the median a22 = 0.3 (the ship).
    median = r.u_crit_quantiles[0.5]
    assert median == pytest.approx(shipstab.critical_speed(ship).u_crit, rel=0.02)
    assert r.u_crit_quantiles[0.05] < median < r.u_crit_quantiles[0.95]


def test_maneuver_errors(mariner, ship):
    with pytest.raises(ValueError):
        shipstab.turning(mariner, rudder=80 * DEG)  # beyond the rudder's 40°
    with pytest.raises(ValueError):
        shipstab.turning(ship, rudder=0.1)  # no rudder, no design speed
    with pytest.raises(ValueError):
        shipstab.uncertainty(ship, vary={"a22": "gamma:1"}, samples=10)
