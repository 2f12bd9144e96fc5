"""The streamed trajectory export (``tetraj.export.stream_trajectory``, issue 30): the streamed CSV is
the unstreamed one byte for byte, the .npz read back by ``numpy.load`` (an independent reader) holds
``Problem.sample``'s values exactly, the CSV's number text is numpy.savetxt's, and a long trajectory
is written in bounded memory (a subprocess's peak RSS against a generous bound; no time is asserted)."""

from __future__ import annotations

import io
import subprocess
import sys
import textwrap

import numpy as np
import oracles as O
import pytest
from tetraj import _core
from tetraj.export import stream_trajectory, write_trajectory_csv


def test_csv_text_is_numpy_savetxt_text():
    rng = np.random.default_rng(7)
    a = rng.standard_normal((50, 9)) * 10.0 ** rng.integers(-12, 12, (50, 9))
    a[0, :] = [0.0, -0.0, 1.0, -2.5, 1e-5, 123456789012.0, 1e300, 5e-324, 0.1]
    expected = io.StringIO()
    np.savetxt(expected, a, delimiter=",", fmt="%.12g")
    assert _core.csv_text(a).decode() == expected.getvalue()


def test_csv_text_refuses_a_1d_array():
    with pytest.raises(_core.InputError, match=r"csv_text\.a: expected a 2-D array, got 1"):
        _core.csv_text(np.zeros(3))


def test_streamed_csv_is_the_unstreamed_csv(paper, tmp_path):
    whole = write_trajectory_csv(
        paper.sample(*O.PAPER_X, dt=1e-2, mode="direct"),
        tmp_path / "whole.csv",
        paper.dof,
        seam=(paper.path.seam_begin, paper.path.seam_end),
    )
    streamed = stream_trajectory(paper, O.PAPER_X, tmp_path / "streamed.csv", rate=100.0, block=7)
    assert streamed.read_bytes() == whole.read_bytes()
    assert len(whole.read_text().splitlines()) == 1 + 1051  # t = 0, 0.01, ..., 10.49, and t_f = 10.498


def test_npz_holds_problem_sample_exactly(paper, tmp_path):
    traj = paper.sample(*O.PAPER_X, dt=1e-2, mode="direct")
    path = stream_trajectory(paper, O.PAPER_X, tmp_path / "t.npz", rate=100.0, block=100)
    with np.load(path) as f:
        assert sorted(f.files) == ["columns", "trajectory"]
        columns, data = list(f["columns"]), f["trajectory"]
    names = [f"{q}{j}" for q in ("q", "qd", "qdd", "tau") for j in range(1, 7)]
    assert columns == ["t", "s", "sd", "sdd", *names, "x", "y", "z", "speed", "seam"]
    assert data.dtype == np.float64
    assert np.all(data[:, -1] == 1.0)  # no leads: the whole path is the seam
    col = {name: data[:, k] for k, name in enumerate(columns)}
    np.testing.assert_array_equal(col["t"], traj.t)
    np.testing.assert_array_equal(col["sd"], traj.sd)
    for j in range(6):
        for name in ("q", "qd", "qdd", "tau"):
            np.testing.assert_array_equal(col[f"{name}{j + 1}"], getattr(traj, name)[:, j])
    np.testing.assert_array_equal(np.c_[col["x"], col["y"], col["z"]], traj.tool_position)
    np.testing.assert_array_equal(col["speed"], traj.tool_speed)


def test_sampler_blocks_are_the_sample_rows(paper):
    traj = paper.sample(*O.PAPER_X, dt=0.05, mode="direct")
    sampler = _core.TrajectorySampler(paper._core, *O.PAPER_X, 0.05, "direct")
    assert sampler.samples == len(traj.t) == 211
    blocks = [sampler.next(50) for _ in range(5)]
    assert [len(b.t) for b in blocks] == [50, 50, 50, 50, 11] and sampler.done == 211
    assert len(sampler.next(50).t) == 0
    np.testing.assert_array_equal(np.vstack([b.q for b in blocks]), traj.q)
    with pytest.raises(_core.InputError, match=r"TrajectorySampler\.count: expected a block of >= 1"):
        sampler.next(0)


# A long trajectory (the paper's rectangle at 20 kHz, 210,000 samples: ~75 MB as a Trajectory and
# ~60 MB as a table if held whole) streamed in blocks of 10,000: the export may add ~20 MB.
LONG = textwrap.dedent(
    """
    import resource, sys
    import tetraj
    from tetraj.export import stream_trajectory
    p = tetraj.load(sys.argv[1])
    x = (10.498, 8.394, 0.568)
    stream_trajectory(p, x, sys.argv[2], rate=1000.0)  # warm: every module and allocation pool
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    stream_trajectory(p, x, sys.argv[2], rate=20000.0)
    print(before, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
    """
)


def test_a_long_trajectory_streams_in_bounded_memory(paper_toml, cli_env, tmp_path):
    out = tmp_path / "long.csv"
    r = subprocess.run(
        [sys.executable, "-c", LONG, str(paper_toml), str(out)],
        env=cli_env,
        capture_output=True,
        text=True,
        check=True,
    )
    before_kb, after_kb = (int(v) for v in r.stdout.split())
    assert len(out.read_text().splitlines()) == 1 + 209961  # t_k = k / 20 kHz up to 10.498 s, and t_f
    assert after_kb - before_kb < 40 * 1024, (before_kb, after_kb)
