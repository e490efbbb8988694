"""Bad input raises ValueError, numerical failure shipstab.SolverError, each with the library's
one-line message (the CLI prints the same text after "error: " / "numerical failure: ")."""

import subprocess

import numpy as np
import pytest

import shipstab


def cli_error(cli, *args):
    done = subprocess.run([cli, *args], capture_output=True, text=True, check=False)
    assert done.returncode == 1, (done.stdout, done.stderr)
    return done.stderr.strip().splitlines()[-1]


def one_line(exc):
    text = str(exc.value)
    assert "\n" not in text and text
    return text


def test_unknown_parameter(ship):
    with pytest.raises(ValueError) as e:
        ship.get("added_mass.a99")
    assert "unknown parameter 'added_mass.a99'" in one_line(e)
    with pytest.raises(ValueError):
        ship.with_({"no_such_key": 1.0})


def test_unphysical_parameter_names_the_key(ship):
    with pytest.raises(ValueError) as e:
        ship.with_({"length": -5.0})
    assert "length" in one_line(e)
    with pytest.raises(ValueError):
        ship.with_({"length": float("nan")})


def test_bad_vessel_file_message_equals_cli(cli, source_dir):
    bad = str(source_dir / "tests" / "data" / "bad" / "damping_nan.toml")
    with pytest.raises(ValueError) as e:
        shipstab.load_vessel(bad)
    assert cli_error(cli, "critical-speed", "--vessel", bad) == "shipstab: error: " + one_line(e)


def test_missing_vessel_file():
    with pytest.raises(ValueError) as e:
        shipstab.load_vessel("/nonexistent/ship.toml")
    assert "/nonexistent/ship.toml" in one_line(e)


@pytest.mark.parametrize("kwargs", [
    dict(duration=-1.0),
    dict(duration=float("inf")),
    dict(initial_velocity=(1.0, 2.0)),
    dict(initial_velocity="abc"),
    dict(force=(1.0, float("nan"), 0.0)),
    dict(force=[(5.0, (1.0, 0.0, 0.0)), (2.0, (0.0, 0.0, 0.0))]),  # times not increasing
    dict(current=(-1.0, 0.0)),
    dict(current=(1.0, 4.0)),
    dict(integrator="euler"),
    dict(output_interval=0.0),
    dict(rudder=0.1),  # the matrix ship has no rudder
])
def test_simulate_rejects(ship, kwargs):
    with pytest.raises(ValueError) as e:
        shipstab.simulate(ship, **kwargs)
    one_line(e)


def test_simulate_step_budget_is_a_solver_error(ship):
    with pytest.raises(shipstab.SolverError) as e:
        shipstab.simulate(ship, duration=100, initial_velocity=(5, 0, 0), max_steps=3)
    assert one_line(e).startswith("simulation failed: ")
    assert issubclass(shipstab.SolverError, RuntimeError)


@pytest.mark.parametrize("kwargs", [
    dict(n=0),
    dict(u_min=5.0, u_max=1.0),
    dict(u_min=float("nan")),
    dict(subsystem="yaw"),
    dict(parameters={"a22": (0.1, 0.6)}),
    dict(parameters={"nope": (0.1, 0.6, 3)}),
    dict(parameters={"a22": (0.1, 0.6, 2.5)}),
])
def test_sweep_rejects(ship, kwargs):
    with pytest.raises(ValueError) as e:
        shipstab.sweep(ship, **kwargs)
    one_line(e)


def test_sweep_parameter_that_breaks_the_model(ship):
    with pytest.raises(ValueError) as e:
        shipstab.sweep(ship, n=3, parameters={"length": (-10.0, 10.0, 3)})
    assert "length" in one_line(e)


def test_critical_speed_rejects_bad_range(ship):
    with pytest.raises(ValueError):
        shipstab.critical_speed(ship, u_min=3.0, u_max=2.0)
    r = shipstab.critical_speed(ship, u_min=0.5, u_max=4.0)  # stable throughout: not an error
    assert r.u_crit is None and r.status == "no-crossing"


def test_other_analyses_reject(ship):
    with pytest.raises(ValueError):
        shipstab.steady_turn(ship, u=float("nan"), r=0.01)
    with pytest.raises(ValueError):
        shipstab.linearize(ship)
    with pytest.raises(ValueError):
        shipstab.linearize(ship, nu=(5.0, 0.0, 0.0), inputs={"delta": 0.1})
    with pytest.raises(ValueError):
        shipstab.nomoto(ship, u=5.0)  # no rudder
    with pytest.raises(ValueError):
        shipstab.tune(ship, free="a22")  # no target
    with pytest.raises(ValueError):
        shipstab.tune(ship, free="a22", critical_speed=3.0, algorithm="NOPE")
    with pytest.raises(ValueError):
        shipstab.pivot(ship, u=6.0, r_max=0.0)
    with pytest.raises(ValueError):
        shipstab.branch(ship, u=6.0, thrust=1e5)


def test_results_are_read_only(ship):
    r = shipstab.critical_speed(ship)
    with pytest.raises(AttributeError):
        r.u_crit = 1.0
    assert isinstance(shipstab.sweep(ship, n=3).u0, np.ndarray)
