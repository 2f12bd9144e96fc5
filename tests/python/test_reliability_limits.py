"""Issue #11, families 1, 3 and 4: every size is bounded before it is allocated (the key named with the
largest value allowed), inputs are strict (no coercion, no way around the checks, non-finite results never
feasible, one-line errors naming the argument), and messages name the cause as the user wrote it.

The bounds are the core's named constants (exposed as ``tetraj._core.MAX_*`` where Python needs one);
the oracle for each bound is the arithmetic of the problem (node count = sum of intervals per segment,
samples = t_f / dt + 2, ...), written out here, not read back from the message.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest
import tetraj
from tetraj import _core
from tetraj.cli import MAX_RUNS, main
from tetraj.config import ConfigError

REPO = Path(__file__).resolve().parents[2]
PAPER = REPO / "examples" / "paper.toml"
X = (10.498, 8.394, 0.568)


@pytest.fixture(scope="module")
def paper():
    return tetraj.load(PAPER)


def _cli(capsys, *args: str) -> tuple[int, str]:
    code = main([str(a) for a in args])
    err = capsys.readouterr().err
    lines = [ln for ln in err.splitlines() if ln.strip()]
    return code, lines[-1] if lines else ""


# ---- 1. every size is bounded before it is allocated ---------------------------------------------


def test_ik_grid_size_is_bounded_naming_ik_ds_and_the_smallest_spacing(paper):
    # Oracle: the node count of the grid, sum over segments of max(min_nodes, ceil(L / ds)) + 1.
    lengths = np.diff(np.asarray(paper.path.boundaries, dtype=float))
    ds = 1e-9
    nodes = sum(max(8, math.ceil(L / ds - 1e-9)) + 1 for L in lengths)
    assert nodes > 1e6
    with pytest.raises(ConfigError) as e:
        tetraj.load(PAPER, overrides=[f"ik.ds={ds}"])
    msg = str(e.value)
    assert msg.startswith(
        "ik.ds: expected a node spacing giving at most 1e6 IK nodes on this path of length "
    )
    assert msg.endswith(f"got 1e-09 ({nodes:.6g} nodes)")
    # the spacing the message proposes is accepted by the same arithmetic (without building it)
    ds_min = float(msg.split("(ds >= ")[1].split(" m)")[0])
    assert sum(max(8, math.ceil(L / ds_min - 1e-9)) + 1 for L in lengths) <= 1e6


@pytest.mark.parametrize(
    ("override", "message"),
    [
        ("ik.min_nodes_per_segment=100000000", "ik.min_nodes_per_segment: expected 3 ... 1e6, got 100000000"),
        ("ik.max_iterations=1000000000", "ik.max_iterations: expected 1 ... 10000, got 1000000000"),
        ("pso.iterations=100000000", "pso.iterations: expected at most 1e6, got 100000000"),
        (
            "pso.iterations=1000000",
            "pso.iterations: expected swarm_size x (iterations + 1) <= 1e8 evaluations "
            "(swarm_size = 300: iterations <= 333332), got 1000000",
        ),
        ("pso.verify_factor=101", "pso.verify_factor: expected an integer 1 ... 100, got 101"),
        ("cost.samples=10000000", "cost.samples: expected 16 ... 1e6 quadrature intervals, got 10000000"),
    ],
)
def test_counts_of_the_configuration_are_bounded(override, message):
    overrides = [override, "pso.swarm_size=300"]
    with pytest.raises(ConfigError) as e:
        p = tetraj.load(PAPER, overrides=overrides)
        p.optimize()  # the [pso] values are checked when the swarm is built (before it runs)
    assert str(e.value) == message


def test_min_nodes_per_segment_bounded_over_the_whole_path(paper):
    # Each value alone is allowed, their sum is not (oracle: (m + 1) x segments).
    with pytest.raises(ConfigError) as e:
        tetraj.load(PAPER, overrides=["ik.min_nodes_per_segment=500000"])
    segments = paper.path.num_segments
    assert str(e.value) == (
        f"ik.min_nodes_per_segment: expected at most 1e6 IK nodes in all on this path of {segments} segments "
        f"(min_nodes_per_segment <= {10**6 // segments - 1}), got 500000 ({(500000 + 1) * segments} nodes)"
    )


def test_evaluation_and_trajectory_sizes_are_bounded(paper):
    with pytest.raises(
        tetraj.InputError,
        match=r"^evaluate.samples: expected 0 \(use options.samples\) ... 4e6, got 100000000$",
    ):
        paper.evaluate(*X, samples=10**8)
    # samples of sample(): the grid k dt up to t_f, t_f on it here (10.498 s / 1e-9 s steps)
    dt = 1e-9
    count = math.floor(X[0] / dt * (1 + 1e-12)) + 1
    with pytest.raises(tetraj.InputError) as e:
        paper.sample(*X, dt=dt)
    assert e.value.field == "sample.dt"
    assert str(e.value).startswith(
        "sample.dt: expected a time step giving at most 2e6 samples over t_f = 10.498 s"
    )
    assert str(e.value).endswith(f"got dt = 1e-09 s ({count:.6g} samples)")
    with pytest.raises(
        tetraj.InputError, match=r"^sample_quadrature.samples: expected 0 .* \.\.\. 2e6, got 3000000$"
    ):
        paper.core.sample_quadrature(*X, samples=3 * 10**6)


def test_evaluate_timing_is_bounded_per_interval_and_in_all(paper):
    s = np.linspace(0.0, paper.path_length, 11)
    sd = np.full(11, 0.1)
    with pytest.raises(tetraj.InputError) as e:
        paper.evaluate_timing(s, sd, substeps=10**8)
    assert str(e.value) == "evaluate_timing.substeps: expected an even number 2 ... 1000, got 100000000"
    s = np.linspace(0.0, paper.path_length, 20001)
    with pytest.raises(tetraj.InputError) as e:
        paper.evaluate_timing(s, np.full(20001, 0.1), substeps=1000)
    # oracle: (gridpoints - 1) x (substeps + 1) = 20000 x 1001
    assert str(e.value).endswith(f"got 20001 gridpoints x 1000 substeps ({20000 * 1001} samples)")


def test_verification_factor_is_bounded_and_named(paper):
    with pytest.raises(tetraj.InputError) as e:
        paper.verify(*X, factor=10**6)
    assert str(e.value) == (
        "verify.factor: expected an integer 1 ... 100 (the verification grid has factor x samples "
        "intervals), got 1000000"
    )
    with pytest.raises(tetraj.InputError) as e:
        tetraj.load(PAPER, overrides=["cost.samples=1000000"]).verify(*X, factor=5)
    assert str(e.value) == (
        "verify.factor: expected factor x samples = 5 x 1000000 <= 4e6 intervals (factor <= 4), got 5"
    )


@pytest.mark.parametrize("passes", [0, 21, 10**9, True, 2.0])
def test_compare_friction_passes_are_bounded(paper, passes):
    from tetraj.compare import time_optimal

    with pytest.raises(ValueError) as e:
        time_optimal(paper, friction_passes=passes)
    assert str(e.value) == (
        f"friction_passes = {passes!r}: expected an integer in 1 ... 20 (each pass is one TOPP-RA run)"
    )


def test_compare_gridpoints_are_bounded_before_the_grid_exists(paper):
    from tetraj.compare import time_optimal

    with pytest.raises(tetraj.InputError) as e:
        time_optimal(paper, gridpoints=10**12)  # np.linspace(0, s_e, 1e12) would need 8 TB
    assert str(e.value) == "compare.gridpoints: expected 3 ... 1e5 gridpoints, got 1000000000000"
    assert _core.MAX_TOPP_GRIDPOINTS == 10**5


def test_cli_runs_and_output_rate_are_refused_before_planning(tmp_path, capsys):
    code, line = _cli(capsys, "plan", PAPER, "--runs", MAX_RUNS + 1)
    assert (code, line) == (
        2,
        f"tetraj: error: --runs: expected a positive integer <= {MAX_RUNS}, got {MAX_RUNS + 1}",
    )
    out = tmp_path / "out"
    code, line = _cli(capsys, "plan", PAPER, "--out", out, "--set", "output.rate=1e9")
    assert code == 2
    # oracle: a plan may last up to pso.t_max = 20 s: 20 s x 1e9 Hz + 2 samples
    assert line.startswith(
        "tetraj: error: output.rate = 1000000000 Hz: expected a time step giving at most 2e7 samples"
    )
    assert line.endswith(f"({20 * 10**9 + 1:.6g} samples) (t_f can reach pso.t_max)")
    assert not out.exists()  # refused before planning: no empty output folder
    # the rate given is quoted with its digits, not rounded to 6 (1000000.5 is not "1e+06")
    code, line = _cli(capsys, "plan", PAPER, "--out", out, "--set", "output.rate=1000000.5")
    assert code == 2 and line.startswith("tetraj: error: output.rate = 1000000.5 Hz: expected a time step")


@pytest.mark.parametrize(("t_f", "dt"), [(X[0], 0.01), (X[0], 0.002), (1.0, 0.25), (2.0, 0.3)])
def test_the_sample_count_is_the_samples_of_a_trajectory(paper, t_f, dt):
    # oracle: the times of the trajectory, 0, dt, 2 dt, ... up to t_f, and t_f itself
    times = np.arange(0.0, t_f * (1 + 1e-12), dt)
    want = len(times) + (not math.isclose(times[-1], t_f, rel_tol=1e-9))
    assert _core.trajectory_samples(t_f, dt, "x") == want
    if t_f == X[0]:
        assert len(paper.sample(*X, dt=dt).t) == want


@pytest.mark.parametrize("t_max", [20.0, 10.498, 7.0])
def test_the_rate_and_step_an_output_rate_message_allows_are_allowed(t_max):
    with pytest.raises(tetraj.InputError) as e:
        _core.trajectory_samples(t_max, 1e-9, "output.rate")
    found = re.search(r"\(dt >= (\S+) s, a rate <= (\S+) Hz\)", str(e.value))
    dt_min, rate_max = float(found[1]), float(found[2])
    assert _core.trajectory_samples(t_max, dt_min, "x") <= _core.MAX_TRAJECTORY_SAMPLES
    assert _core.trajectory_samples(t_max, 1.0 / rate_max, "x") <= _core.MAX_TRAJECTORY_SAMPLES
    # and little more is refused: the bounds are within 1e-8 of the true ones
    for dt in (dt_min * (1 - 1e-8), 1.0 / (rate_max * (1 + 1e-8))):
        with pytest.raises(tetraj.InputError):
            _core.trajectory_samples(t_max, dt, "x")


# ---- 3. strict inputs ----------------------------------------------------------------------------


def test_options_handed_back_are_copies_that_cannot_bypass_validation(paper):
    opts = paper.core.options
    opts.samples = 5  # a copy: the problem's own options were validated and do not change
    opts.ik.ds = 1e-12
    assert paper.core.options.samples == 1000 and paper.core.options.ik.ds == 1e-3
    # 1000 intervals, of which the closed-form cruise samples the ramps' at a quarter of the density by
    # Gauss-Lobatto: 79 samples (5 would leave far fewer)
    assert paper.evaluate(*X).samples == 79
    # the copy, handed to the core, is validated again
    with pytest.raises(tetraj.InputError, match=r"^ProblemOptions.samples: expected 16 \.\.\. 1e6"):
        _core.Problem(paper.robot, paper.path, paper.joint_path.q_start, opts)


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (
            lambda p: p.evaluate_timing(*_grid(p), substeps=2.7),
            "evaluate_timing.substeps: expected an integer, got 2.7",
        ),
        (
            lambda p: p.evaluate_timing(*_grid(p), substeps=True),
            "evaluate_timing.substeps: expected an integer, got True",
        ),
        (
            lambda p: p.evaluate_timing(_grid(p)[0], ["0.1"] * 11),
            "evaluate_timing.sd: expected a 1-D array of real numbers, got an array of dtype <U3 and "
            "shape (11,)",
        ),
        (
            lambda p: p.evaluate_timing(_grid(p)[0], [True] * 11),
            "evaluate_timing.sd: expected a 1-D array of real numbers, got an array of dtype bool and "
            "shape (11,)",
        ),
        (
            lambda p: p.evaluate_timing(_grid(p)[0], np.full(11, 0.1 + 0j)),
            "evaluate_timing.sd: expected a 1-D array of real numbers, got an array of dtype complex128 "
            "and shape (11,)",
        ),
        (
            lambda p: p.verify(*X, factor=0),
            "verify.factor: expected an integer 1 ... 100 (the verification grid has factor x samples "
            "intervals), got 0",
        ),
        (lambda p: p.verify(*X, factor=2.5), "verify.factor: expected an integer, got 2.5"),
        (lambda p: p.evaluate(*X, samples=2000.5), "evaluate.samples: expected an integer, got 2000.5"),
        (lambda p: p.evaluate(*X, threads=True), "evaluate.threads: expected an integer, got True"),
        (lambda p: p.evaluate(*X, mode=3), "evaluate.mode: expected a str, got 3"),
        (lambda p: p.core.evaluate("ten", 8.0, 0.5), "evaluate.t_f: expected a real number, got 'ten'"),
        (lambda p: p.core.sample(10.0, 8.0, 0.5, 1j), "sample.dt: expected a real number, got 1j"),
        (
            lambda p: _core.PsoOptions(swarm_size="fifty"),
            "PsoOptions.swarm_size: expected an integer, got 'fifty'",
        ),
        (
            lambda p: setattr(_core.IkOptions(), "ds", "1e-3"),
            "IkOptions.ds: expected a real number, got '1e-3'",
        ),
        (
            lambda p: setattr(_core.PsoOptions(), "iterations", 2.5),
            "PsoOptions.iterations: expected an integer, got 2.5",
        ),
        (lambda p: p.optimize(progress=3), "optimize.progress: expected a callable or None, got 3"),
    ],
)
def test_wrong_types_are_refused_in_one_line_naming_the_argument(paper, call, message):
    with pytest.raises(tetraj.InputError) as e:
        call(paper)
    assert str(e.value) == message
    assert "\n" not in str(e.value) and "incompatible function arguments" not in str(e.value)


def _grid(p):
    return np.linspace(0.0, p.path_length, 11), np.full(11, 0.1)


def test_a_str_where_a_list_is_expected_is_refused_not_iterated():
    with pytest.raises(ConfigError) as e:
        tetraj.load(PAPER, overrides="pso.seed=3")
    assert str(e.value) == (
        "overrides: expected a list of KEY=VALUE strings or a mapping of keys to values, got 'pso.seed=3' "
        "(write ['pso.seed=3'])"
    )
    with pytest.raises(ConfigError, match=r"^overrides: expected KEY=VALUE strings, got 3$"):
        tetraj.load(PAPER, overrides=[3])


def test_non_finite_results_are_never_feasible(paper):
    # t_f = 1e-300: s̈_max ~ s_e / t_f^2 overflows; t_f = 1e-150: the torques overflow.
    for t_f in (1e-300, 1e-150):
        ev = paper.evaluate(t_f, 0.0, 0.0)
        assert not ev.feasible
        assert not math.isfinite(ev.J) and ev.fitness == math.inf  # ranks last in a swarm, never NaN
    s = np.linspace(0.0, paper.path_length, 11)
    te = paper.evaluate_timing(s, np.full(11, 1e300))  # sd^2 overflows
    assert not te.feasible
    assert te.J == math.inf  # (docs/errors.md: +inf, never NaN) and why
    assert te.overflow == (
        "the torques are not finite at s = 0 m (sd = 1e+300 m/s, sdd = 0 m/s^2: sd^2 or the dynamics "
        "overflow)"
    )
    assert paper.evaluate_timing(s, np.full(11, 1e-3)).overflow == ""
    # a finite timing of the same grid stays feasible or not on its merits (oracle: slow enough)
    assert paper.evaluate_timing(s, np.full(11, 1e-3)).feasible


# ---- 4. messages name the cause ------------------------------------------------------------------


def test_json_into_a_directory_names_the_directory_before_any_work(tmp_path, capsys):
    code, line = _cli(capsys, "evaluate", PAPER, *X, "--json", tmp_path)
    assert (code, line) == (
        2,
        f"tetraj: error: {tmp_path}: is a directory; expected a file name (e.g. DIR/result.json)",
    )
    code, line = _cli(capsys, "plan", PAPER, "--json", tmp_path)
    assert (code, line) == (
        2,
        f"tetraj: error: {tmp_path}: is a directory; expected a file name (e.g. DIR/result.json)",
    )
    assert list(tmp_path.iterdir()) == []  # no temporary file left


def test_a_urdf_robot_is_told_about_its_urdf_joints_not_robot_dh():
    with pytest.raises(ConfigError) as e:
        tetraj.load(REPO / "examples" / "ur5_surface.toml", overrides=["robot.tau_max=[1, 2]"])
    assert "robot.dh" not in str(e.value)
    assert str(e.value) == (
        "robot.tau_max: expected 6 numbers (one per joint: the URDF chain has 6 joints), or one number "
        "for all joints, got [1, 2]"
    )


def test_a_radius_that_does_not_fit_is_printed_apart_from_the_largest_that_does():
    # The paper's edge P2 -> P3 is 0.2 m long: two arcs of r need 2 r (90 deg corners), so r <= 0.1 m.
    r = 0.10000000001
    with pytest.raises(ConfigError) as e:
        tetraj.load(PAPER, overrides=[f"path.corner_radius={r}"])
    msg = str(e.value)
    assert msg.startswith(
        f"path.corner_radius: {r} m does not fit on the edge corners[1] -> corners[2] (length 0.2 m"
    )
    need = float(msg.split("the two arcs need ")[1].split(" m")[0])
    largest = float(msg.split("the largest radius that fits is ")[1].split(" m")[0])
    # the printed numbers tell the story: the need exceeds the length, the largest radius is below r
    assert need > 0.2 and need == pytest.approx(2 * r, rel=1e-12)
    assert largest < r and largest == pytest.approx(0.1, rel=1e-12)
