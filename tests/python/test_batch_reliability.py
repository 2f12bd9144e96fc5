"""Batches that fail well (issue 29): the bound on the number of problems, the results table appended row
by row and read back whole or refused by name, engines that give up on an unreachable address within
their timeout, SIGTERM and a second Ctrl-C ending in exit 130 with the table whole, and a resume digest
that covers everything that changes a result.

Every batch here plans tiny problems (a few ms each); the subprocess tests take ~2-4 s each.
"""

from __future__ import annotations

import argparse
import csv
import io
import json
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest
import tetraj
from tetraj.batch import cli as batch_cli
from tetraj.batch.spec import MAX_BATCH_PROBLEMS
from tetraj.cli import main as cli_main

TINY = ["ik.ds=0.004", "cost.samples=200", "pso.verify_factor=1", "pso.swarm_size=6", "pso.iterations=4"]

#: The columns of a table sweeping pso.seed, written out.
HEADER = (
    "index,problem,file,pso.seed,seed,t_f,t_u,t_a,J,J_e,feasible,binding,binding_ratio,wall_time,status,"
    "error_type,error,digest"
)


def _spec(tmp: Path, paper_toml: Path, body: str, name: str = "spec.toml") -> Path:
    path = tmp / name
    path.write_text(f"base = {json.dumps(str(paper_toml))}\nset = {json.dumps(TINY)}\n{body}")
    return path


def _closed_port() -> int:
    """A local TCP port nobody listens on (bound, then released)."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


# ---- 1. the bound on the number of problems -------------------------------------------------------


def test_a_spec_over_the_bound_is_refused_before_any_work(paper_toml, tmp_path, capsys):
    seeds = list(range(1000))
    spec = _spec(tmp_path, paper_toml, f'[grid]\n"pso.seed" = {seeds}\n"cost.w2" = {[1e-4] * 1000}\n')
    out = tmp_path / "out"
    start = time.perf_counter()
    assert cli_main(["batch", str(spec), "--out", str(out)]) == 2
    elapsed = time.perf_counter() - start
    err = capsys.readouterr().err
    assert err == (
        f"tetraj: error: batch spec {spec}: grid.pso.seed: expected at most 100000 problems in a batch, "
        "got 1000000 (base (1) x cases (1) x grid.pso.seed (1000) x grid.cost.w2 (1000)); split the batch "
        "or sweep fewer values\n"
    )
    assert elapsed < 1.0 and not out.exists()  # nothing expanded, nothing written


def test_the_bound_itself_is_allowed_and_one_more_is_not(paper_toml):
    assert MAX_BATCH_PROBLEMS == 100_000
    from tetraj.batch.spec import count_problems

    spec = {"grid": {"pso": {"seed": list(range(1000))}}, "cases": [{}] * 100}
    assert count_problems(spec, "configs", 1) == 100_000
    with pytest.raises(tetraj.ConfigError, match=r"^configs: expected at most 100000 problems.*got 100001 "):
        count_problems({"cases": [{}]}, "configs", 100_001)


# ---- 1. the table: appended row by row, written whole at the end ----------------------------------


def test_rows_are_appended_to_the_same_file_and_the_end_writes_the_table_in_order(paper_toml, tmp_path):
    spec = _spec(tmp_path, paper_toml, '[grid]\n"pso.seed" = [5, 6, 7, 8]\n')
    out = tmp_path / "out"
    seen = []

    def look(outcome, finished, total):
        path = out / "results.csv"
        text = path.read_text()
        lines = text.splitlines()
        assert text.endswith("\n") and lines[0] == HEADER and len(lines) == finished + 1
        assert not (out / "results.json").exists()  # written when the batch ends
        seen.append((os.stat(path).st_ino, lines[-1].split(",")[0]))

    batch = tetraj.plan_batch(spec, out=out, workers=2, on_outcome=look)
    assert len({ino for ino, _ in seen}) == 1  # one file grown row by row, never replaced mid-run
    assert sorted(int(i) for _, i in seen) == [0, 1, 2, 3]
    rows = list(csv.reader(io.StringIO((out / "results.csv").read_text())))
    assert ",".join(rows[0]) == HEADER and [r[0] for r in rows[1:]] == ["0", "1", "2", "3"]
    assert [r[3] for r in rows[1:]] == ["5", "6", "7", "8"]
    doc = json.loads((out / "results.json").read_text())
    assert doc["interrupted"] is False and [r["pso.seed"] for r in doc["rows"]] == [5, 6, 7, 8]
    assert batch.outcomes[2].row["seed"] == 7


def test_a_resumed_batch_reads_the_csv_back_exactly(paper_toml, tmp_path):
    spec = _spec(tmp_path, paper_toml, '[grid]\n"pso.seed" = [5, 6, 7]\n')
    first = tetraj.plan_batch(spec, out=tmp_path / "out")
    (tmp_path / "out" / "results.json").unlink()  # the CSV alone is what a resume reads
    again = tetraj.plan_batch(spec, out=tmp_path / "out")
    assert again.resumed == 3 and all(o.result is None for o in again.outcomes)
    assert again.rows == first.rows  # every value bit for bit, types included
    assert isinstance(again.rows[0]["t_f"], float) and again.rows[0]["feasible"] is True


# ---- 5. resume from a damaged table ----------------------------------------------------------------


@pytest.mark.parametrize(
    ("damage", "detail"),
    [
        (lambda t: t[: len(t) - 7], "its last line, line 3, is incomplete"),
        (lambda t: "not a table\n", "its first line is not the header of a tetraj results table"),
        (lambda t: t.replace(",feasible,", ",yes,", 1), "its first line is not the header"),
        (lambda t: t + "3,x\n", "row 3 has 2 cells, the header 18"),
        (lambda t: t.replace(",yes,", ",maybe,", 1), "row 1 has a cell that is not a tetraj value"),
    ],
)
def test_a_damaged_table_is_named_with_what_to_do(paper_toml, tmp_path, capsys, damage, detail):
    spec = _spec(tmp_path, paper_toml, '[grid]\n"pso.seed" = [5, 6]\n')
    out = tmp_path / "out"
    assert cli_main(["batch", str(spec), "--out", str(out)]) == 0
    path = out / "results.csv"
    path.write_text(damage(path.read_text()))
    capsys.readouterr()
    assert cli_main(["batch", str(spec), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"tetraj: error: --out: {path}: the results table being resumed is damaged (")
    assert detail in err and err.endswith(
        "); plan everything again with --restart (resume=False), or delete the file\n"
    )
    assert err.count("\n") == 1
    assert cli_main(["batch", str(spec), "--out", str(out), "--restart"]) == 0  # the way out works


def test_a_table_that_is_not_text_is_named(tmp_path):
    (tmp_path / "results.csv").write_bytes(b"index,\xff\xfe\n")
    with pytest.raises(tetraj.ConfigError, match=r"damaged \(not UTF-8 text at byte 6\)"):
        tetraj.batch.table.read_rows(tmp_path)


def _finish_args(out: Path, restart: bool) -> argparse.Namespace:
    return argparse.Namespace(out=str(out), restart=restart)


@pytest.mark.parametrize("restart", [False, True])
def test_the_resume_hint_never_repeats_restart(restart, tmp_path, capsys):
    batch = tetraj.batch.run.Batch([], ["pso.seed"], interrupted=True, total=4)
    assert batch_cli._finish(batch, _finish_args(tmp_path, restart)) == 130
    again = "the same command without --restart" if restart else "the same command"
    assert capsys.readouterr().err == (
        f"tetraj: interrupted: 0 of 4 problem(s) finished; kept in {tmp_path / 'results.csv'}, "
        f"run {again} to resume\n"
    )


# ---- 2. engines that fail fast ---------------------------------------------------------------------


@pytest.mark.parametrize(("engine", "option"), [("dask", "--scheduler"), ("ray", "--address")])
def test_an_unreachable_address_fails_in_one_line_within_the_timeout(engine, option, paper_toml, capsys):
    port = _closed_port()
    address = f"tcp://127.0.0.1:{port}" if engine == "dask" else f"127.0.0.1:{port}"
    start = time.perf_counter()
    argv = ["batch", str(paper_toml), "--engine", engine, option, address, "--connect-timeout", "1.5"]
    assert cli_main(argv) == 2
    assert time.perf_counter() - start < 1.5
    what = "Dask scheduler (--scheduler)" if engine == "dask" else "Ray cluster (--address)"
    assert capsys.readouterr().err == (
        f"tetraj: error: address: the {what} '{address}' did not answer within 1.5 s (Connection refused); "
        "is it running? (raise --connect-timeout for a slow network)\n"
    )


def test_an_address_that_never_answers_gives_up_at_the_timeout(paper_toml):
    # A listening socket whose backlog is full: the next connection is never accepted (no SYN-ACK).
    with socket.socket() as server:
        server.bind(("127.0.0.1", 0))
        server.listen(0)
        port = server.getsockname()[1]
        fillers = []
        try:
            for _ in range(16):  # until the backlog is full (Linux: after backlog + 1 connections)
                fillers.append(socket.create_connection(("127.0.0.1", port), timeout=0.2))
        except TimeoutError:
            pass
        start = time.perf_counter()
        with pytest.raises(tetraj.ConfigError, match=r"did not answer within 0\.5 s \(no answer\)"):
            tetraj.plan_batch(paper_toml, engine="ray", address=f"127.0.0.1:{port}", connect_timeout=0.5)
        elapsed = time.perf_counter() - start
        for f in fillers:
            f.close()
    assert elapsed < 2.0


def test_a_port_that_is_not_a_dask_scheduler_gives_up_at_the_timeout(paper_toml):
    # Listening (the kernel completes the TCP handshake) but never speaking: Dask's Client would wait
    # for its handshake forever, whatever its own timeout.
    import dask.distributed  # noqa: F401  (imported here: the time measured is the connection's)

    with socket.socket() as server:
        server.bind(("127.0.0.1", 0))
        server.listen(8)
        address = f"tcp://127.0.0.1:{server.getsockname()[1]}"
        start = time.perf_counter()
        with pytest.raises(tetraj.ConfigError) as e:
            tetraj.plan_batch(paper_toml, engine="dask", address=address, connect_timeout=0.5)
        elapsed = time.perf_counter() - start
    assert str(e.value) == (
        f"address: the Dask scheduler (--scheduler) {address!r} did not answer within 0.5 s (it accepts "
        "connections but no Dask handshake came: is it a Dask scheduler?)"
    )
    assert elapsed < 1.5


@pytest.mark.parametrize("timeout", [0, -1, 601, float("nan"), "10", True])
def test_the_connect_timeout_is_bounded(paper_toml, timeout):
    with pytest.raises(
        tetraj.ConfigError,
        match=r"^connect_timeout \(--connect-timeout\): expected a time > 0 and <= 600 s, got ",
    ):
        tetraj.plan_batch(paper_toml, engine="dask", address="tcp://127.0.0.1:1", connect_timeout=timeout)


# ---- 2, 6. SIGTERM and a second Ctrl-C: exit 130, the table whole ---------------------------------


def _start_slow_batch(spec: Path, out: Path, cli_env: dict, engine: str = "threads") -> subprocess.Popen:
    cmd = [sys.executable, "-m", "tetraj", "batch", str(spec), "--out", str(out), "--workers", "2"]
    cmd += ["--engine", engine]
    cmd += ["--set", "pso.swarm_size=20", "pso.iterations=300"]  # ~0.1 s a plan: time to interrupt
    proc = subprocess.Popen(
        cmd, env=cli_env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True
    )
    path, deadline = out / "results.csv", time.monotonic() + 60
    while time.monotonic() < deadline and (not path.exists() or len(path.read_text().splitlines()) < 3):
        time.sleep(0.02)
    return proc


def _check_stopped(proc: subprocess.Popen, out: Path, sent: float) -> None:
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert (
        time.monotonic() - sent < 15.0
    )  # measured on 2 loaded cores: 0.1-0.5 s threads, 3.5-5.5 s Dask, Ray
    assert "terminate called" not in err and "Traceback" not in err, err
    assert err.splitlines()[-1].endswith(f"kept in {out / 'results.csv'}, run the same command to resume")
    doc = json.loads((out / "results.json").read_text())
    assert doc["interrupted"] is True and len(doc["rows"]) >= 2
    lines = (out / "results.csv").read_text().splitlines()
    assert lines[0] == HEADER and len(lines) == len(doc["rows"]) + 1


@pytest.mark.parametrize("signals", [(signal.SIGTERM,), (signal.SIGINT, signal.SIGINT, signal.SIGINT)])
def test_sigterm_and_repeated_ctrl_c_end_in_exit_130_with_the_table_whole(
    signals, paper_toml, tmp_path, cli_env
):
    spec = _spec(tmp_path, paper_toml, f'[grid]\n"pso.seed" = {list(range(40))}\n')
    out = tmp_path / "out"
    proc = _start_slow_batch(spec, out, cli_env)
    sent = time.monotonic()
    for sig in signals:  # to the process group, as a terminal or `timeout -s INT` does, 2 ms apart
        os.killpg(proc.pid, sig)
        time.sleep(0.002)
    _check_stopped(proc, out, sent)


@pytest.mark.parametrize("engine", ["processes", "dask"])
def test_every_engine_stops_once_whatever_signals_follow(engine, paper_toml, tmp_path, cli_env):
    # to the process group: the engine's worker processes get them too (Dask's would print their own
    # KeyboardInterrupt tracebacks; checked in _check_stopped). Ray (the same code path, ~35 s here
    # for ray.init and its workers) was run by hand: exit 130, the table whole.
    spec = _spec(tmp_path, paper_toml, f'[grid]\n"pso.seed" = {list(range(40))}\n')
    out = tmp_path / "out"
    proc = _start_slow_batch(spec, out, cli_env, engine=engine)
    sent = time.monotonic()
    for sig in (signal.SIGINT, signal.SIGINT, signal.SIGTERM, signal.SIGINT):
        os.killpg(proc.pid, sig)
        time.sleep(0.002)
    _check_stopped(proc, out, sent)


def _endless_job(paper_toml: Path) -> dict:
    """A job (tetraj.batch.spec's plain dict) whose PSO would run for a minute (the most iterations)."""
    config = tetraj.load(paper_toml, TINY)
    options = {"swarm_size": 6, "iterations": 10**6}
    return {
        "index": 0,
        "name": "endless",
        "file": None,
        "keys": {},
        "config": config,
        "overrides": {},
        "options": options,
    }


def test_a_batch_token_stops_its_plans_in_a_worker_and_no_other(paper_toml):
    """What the Dask engine runs on each worker on a Ctrl-C: tetraj.batch.stops.stop(token) stops the
    batch's running plans at their next PSO iteration (they return None, unreported) and waits for
    them; another batch's plan in the same process keeps running."""
    import threading

    from tetraj.batch import run_job, stops

    job, got = _endless_job(paper_toml), {}

    def plan(token):
        got[token] = run_job(job, token=token)

    threads = {t: threading.Thread(target=plan, args=(t,), daemon=True) for t in ("mine", "other")}
    for t in threads.values():
        t.start()
    deadline = time.monotonic() + 30
    while stops.running_plans() < 2 and time.monotonic() < deadline:
        time.sleep(0.01)
    assert stops.running_plans("mine") == stops.running_plans("other") == 1
    assert stops.stop("mine") == 0  # none left running: it waited for the plan's return
    time.sleep(0.3)  # the other batch's plan goes on (a stop reaching it ends it within an iteration, ~1 ms)
    assert got == {"mine": None} and threads["other"].is_alive() and stops.running_plans("other") == 1
    assert stops.stop("other") == 0 and got == {"mine": None, "other": None}
    assert stops.running_plans() == 0


def test_a_worker_process_stops_its_plans_before_it_ends(paper_toml):
    """The cause of "terminate called without an active exception" from a Dask worker: a plan left
    running on a daemon thread while the worker's interpreter finalises aborts the process when it
    returns and takes the GIL back. A worker process's exit (atexit) stops its plans and waits for
    them, so the plan returns before finalisation (here: a process whose main thread ends while its
    daemon thread plans)."""
    script = f"""
import atexit, sys, threading, time
sys.path.insert(0, {str(Path(__file__).parent)!r})
import test_batch_reliability as T
from tetraj.batch import run_job, stops
job, got = T._endless_job(T.Path({str(paper_toml)!r})), {{}}
def plan():
    got["outcome"] = run_job(job, token="batch")
thread = threading.Thread(target=plan, daemon=True)
# registered first, so run last (after the one tetraj.batch.stops registers with the plan): was the
# plan stopped and returned before the interpreter finalises?
atexit.register(lambda: (thread.join(20), print("at exit:", got, flush=True)))
thread.start()
deadline = time.monotonic() + 30
while not stops.running_plans() and time.monotonic() < deadline:
    time.sleep(0.01)
time.sleep(0.2)  # the PSO runs
print("main ends", flush=True)
"""
    start = time.monotonic()
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    # without the stop at exit: "at exit: {}" after the 20 s join (the plan still running)
    assert done.stdout.splitlines() == ["main ends", "at exit: {'outcome': None}"], done.stdout
    assert "terminate called" not in done.stderr and "Traceback" not in done.stderr
    assert time.monotonic() - start < 15


@pytest.mark.parametrize("signals", [(signal.SIGTERM,), (signal.SIGINT, signal.SIGINT, signal.SIGINT)])
def test_a_plan_stops_once_whatever_signals_follow(signals, paper_toml, tmp_path, cli_env):
    cmd = [sys.executable, "-m", "tetraj", "plan", str(paper_toml), "--out", str(tmp_path / "out")]
    proc = subprocess.Popen(
        [*cmd, "--set", "pso.iterations=1000000"],
        env=dict(cli_env, PYTHONUNBUFFERED="1"),
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )
    assert proc.stdout.readline().startswith("tetraj ")  # the banner: the swarm starts
    time.sleep(0.3)
    for sig in signals:
        os.killpg(proc.pid, sig)
        time.sleep(0.002)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert err.splitlines()[-1] == "tetraj: interrupted" and err.count("tetraj: interrupted") == 1
    assert "Traceback" not in err and "terminate called" not in err


def test_the_cli_raises_on_the_first_signal_only():
    from tetraj.interrupts import interrupt_once

    before = signal.getsignal(signal.SIGINT), signal.getsignal(signal.SIGTERM)
    raised = []
    with interrupt_once():
        for sig in (signal.SIGTERM, signal.SIGINT, signal.SIGTERM):
            try:
                os.kill(os.getpid(), sig)
                time.sleep(0.01)  # the handler runs here
            except KeyboardInterrupt:
                raised.append(sig)
    assert raised == [signal.SIGTERM]  # SIGTERM is a Ctrl-C; the later ones change nothing
    assert (signal.getsignal(signal.SIGINT), signal.getsignal(signal.SIGTERM)) == before
    try:  # the process's own command: once stopped, a signal after its end changes nothing either
        with pytest.raises(KeyboardInterrupt), interrupt_once(last=True):
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(0.01)
        assert signal.getsignal(signal.SIGINT) == signal.getsignal(signal.SIGTERM) == signal.SIG_IGN
    finally:
        signal.signal(signal.SIGINT, before[0])
        signal.signal(signal.SIGTERM, before[1])


# ---- the digest covers everything that changes a result ---------------------------------------------


def test_a_changed_override_or_file_content_replans_its_rows(paper_toml, tmp_path):
    config = tmp_path / "robot.toml"
    config.write_text(paper_toml.read_text())
    grid = '[grid]\n"pso.seed" = [5, 6]\n'
    spec = tmp_path / "spec.toml"
    spec.write_text(f"base = 'robot.toml'\nset = {json.dumps(TINY)}\n{grid}")
    out = tmp_path / "out"
    assert tetraj.plan_batch(spec, out=out).resumed == 0
    assert tetraj.plan_batch(spec, out=out).resumed == 2  # the same: read back
    spec.write_text(f"base = 'robot.toml'\nset = {json.dumps([*TINY, 'cost.w2=0.0003'])}\n{grid}")
    assert tetraj.plan_batch(spec, out=out).resumed == 0  # the spec's set = [...] changed
    assert tetraj.plan_batch(spec, out=out, overrides=["cost.w1=2"]).resumed == 0  # --set
    config.write_text(paper_toml.read_text().replace("[pso]", "[pso]\nlimit_margin = 0.99", 1))
    assert tetraj.plan_batch(spec, out=out, overrides=["cost.w1=2"]).resumed == 0  # the file's content


def test_a_changed_pose_file_replans_its_rows(tmp_path, paper_config):
    seam = tmp_path / "seam.csv"
    rows = ["0.30,0.00,0.0,3.14159,0,0", "0.35,0.00,0.0,3.14159,0,0", "0.35,0.05,0.0,3.14159,0,0"]
    seam.write_text("x,y,z,roll,pitch,yaw\n" + "\n".join(rows) + "\n")
    paper_config["path"] = {"type": "poses", "file": str(seam), "blend_radius": 0.01}
    out = tmp_path / "out"
    first = tetraj.plan_batch(paper_config, overrides=TINY, out=out)
    assert first.outcomes[0].status == "feasible"
    assert tetraj.plan_batch(paper_config, overrides=TINY, out=out).resumed == 1
    seam.write_text(seam.read_text().replace("0.35,0.05", "0.35,0.06"))
    assert tetraj.plan_batch(paper_config, overrides=TINY, out=out).resumed == 0


# ---- exit codes and the progress counts ------------------------------------------------------------


def test_a_batch_with_an_infeasible_row_and_no_error_exits_3(paper_toml, tmp_path, capsys):
    spec = _spec(tmp_path, paper_toml, '[[cases]]\n"pso.seed" = 1\n[[cases]]\n"robot.qd_max" = 0.01\n')
    assert cli_main(["batch", str(spec)]) == 3
    assert "2 of 2 problem(s): 1 feasible, 1 infeasible, 0 error(s)" in capsys.readouterr().out


def test_the_progress_counts_infeasible_rows_and_errors_apart(paper_toml, tmp_path):
    body = "".join(
        f"[[cases]]\n{case}\n"
        for case in ('"robot.qd_max" = 0.01', '"robot.qd_max" = 0.02', '"pso.bounds" = "x"', '"pso.seed" = 2')
    )
    progress = batch_cli._Progress(io.StringIO(), "batch")
    tetraj.plan_batch(_spec(tmp_path, paper_toml, body), on_outcome=progress.update)
    assert (progress.infeasible, progress.errors) == (2, 1)


def test_settle_finishes_each_step_whatever_signals_arrive():
    from tetraj.interrupts import held_signals, settle

    calls = []

    def step():
        calls.append(len(calls))
        if len(calls) == 1:
            raise KeyboardInterrupt  # a second Ctrl-C that landed before the handlers were swapped
        os.kill(os.getpid(), signal.SIGINT)  # one during the step: ignored
        os.kill(os.getpid(), signal.SIGTERM)

    before = signal.getsignal(signal.SIGINT), signal.getsignal(signal.SIGTERM)
    settle(step, lambda: calls.append("next"))
    assert calls == [0, 1, "next"]
    assert (signal.getsignal(signal.SIGINT), signal.getsignal(signal.SIGTERM)) == before  # restored
    with held_signals():
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(0.01)
