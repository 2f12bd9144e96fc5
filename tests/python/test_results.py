"""The result types (tetraj.results): plain picklable data, every field the core's field of the same
name, ``to_dict()`` with literal keys in a literal order; and the package's public names."""

import dataclasses
import json
import pickle

import numpy as np
import pytest
import tetraj

SMALL = {"swarm_size": 6, "iterations": 3}

EVALUATION_KEYS = [
    "t_f", "t_u", "t_a", "t_b", "sdd_max", "sd_max", "J_t", "J_e", "J", "penalty", "fitness",
    "violation", "feasible", "max_ratio", "mode", "samples", "conditioning", "uniform_share",
    "outside_box", "max_abs", "ratio", "at_t", "at_s", "at_segment", "limits", "h", "binding",
]  # fmt: skip
RESULT_KEYS = [
    "seed", "x", "t_f", "t_u", "t_a", "fitness", "penalty", "J", "J_t", "J_e", "violation", "feasible",
    "threads", "evaluations", "wall_time", "uniform_share", "mode", "best", "verification",
]  # fmt: skip
HISTORY_KEYS = ["history", "history_violation", "history_x"]
TIMING_KEYS = [
    "t_f", "J_t", "J_e", "J", "violation", "feasible", "sd_max", "samples", "max_ratio",
    "max_abs", "ratio", "at_t", "at_s", "limits", "binding", "overflow",
]  # fmt: skip
BINDING_KEYS = ["quantity", "joint", "label", "ratio", "t", "s", "segment"]
QUANTITY_KEYS = ["tau", "qd", "qdd"]


@pytest.fixture(scope="module")
def evaluation(paper, paper_x):
    return paper.evaluate(*paper_x)


@pytest.fixture(scope="module")
def result(paper):
    return paper.optimize(seed=3, threads=1, **SMALL)


@pytest.fixture(scope="module")
def trajectory(paper, paper_x):
    return paper.sample(*paper_x, dt=0.05)


@pytest.fixture(scope="module")
def timing(paper):
    s = np.linspace(0.0, paper.path_length, 41)
    return paper.evaluate_timing(s, np.full(41, 0.05))


def test_public_names_of_the_package():
    assert tetraj.__all__ == [
        "__version__", "TetrajError", "InputError", "PathError", "ConfigError", "load", "Problem",
        "Evaluation", "Binding", "Result", "Trajectory", "TimingEvaluation", "plan_many", "plan_batch",
        "plan_config", "Outcome", "Batch", "BatchItemError",
    ]  # fmt: skip
    assert all(hasattr(tetraj, name) for name in tetraj.__all__)
    assert tetraj.TimingEvaluation is tetraj.results.TimingEvaluation


def test_evaluation_dict_keys_in_order(evaluation):
    doc = evaluation.to_dict()
    assert list(doc) == EVALUATION_KEYS
    assert list(doc["binding"]) == BINDING_KEYS
    assert list(doc["conditioning"]) == ["min_sigma", "s", "segment", "ill_conditioned_nodes"]
    for name in ("max_abs", "ratio", "at_t", "at_s", "at_segment", "limits"):
        assert list(doc[name]) == QUANTITY_KEYS
    assert doc["binding"]["label"] == f"{evaluation.binding.quantity} of joint {evaluation.binding.joint + 1}"
    assert doc["max_ratio"] == evaluation.binding.ratio and doc["mode"] == "structured"


def test_result_dict_keys_in_order(result):
    assert list(result.to_dict()) == RESULT_KEYS + HISTORY_KEYS
    doc = result.to_dict(history=False)
    assert list(doc) == RESULT_KEYS
    assert doc["mode"] == {"cruise_speed": 0.0, "total_time": 0.0}
    assert list(doc["best"]) == EVALUATION_KEYS and list(doc["verification"]) == EVALUATION_KEYS
    assert doc["verification"]["mode"] == "direct" and doc["best"]["mode"] == "structured"


def test_timing_evaluation_dict_keys_in_order(timing):
    assert list(timing.to_dict()) == TIMING_KEYS
    assert list(timing.to_dict(arrays=True)) == [*TIMING_KEYS, "s", "sd", "sdd", "t"]
    doc = timing.to_dict(arrays=True)
    assert len(doc["s"]) == len(doc["sd"]) == len(doc["t"]) == 41 and len(doc["sdd"]) == 40


def test_every_field_is_the_cores_field_of_its_name(paper, paper_x, evaluation, trajectory):
    core = paper.core.evaluate(*paper_x, mode="structured", samples=0, threads=1)
    for name in ("t_f", "t_u", "t_a", "t_b", "sdd_max", "sd_max", "J_t", "J_e", "J", "penalty", "fitness"):
        assert getattr(evaluation, name) == getattr(core, name), name
    assert evaluation.samples == core.samples and evaluation.feasible == core.feasible
    for name in ("max_abs", "ratio", "at_t", "at_s", "at_segment"):
        rows = np.asarray(getattr(core, name))
        for i, q in enumerate(QUANTITY_KEYS):
            np.testing.assert_array_equal(getattr(evaluation, name)[q], rows[i], err_msg=name)
    assert evaluation.at_segment["tau"].dtype.kind == "i"
    np.testing.assert_array_equal(evaluation.h, np.asarray(core.h))
    b = core.binding
    assert dataclasses.astuple(evaluation.binding) == (b.quantity, b.joint, b.ratio, b.t, b.s, b.segment)
    assert evaluation.conditioning["min_sigma"] == core.min_sigma
    core_tr = paper.core.sample(*paper_x, 0.05, mode="direct")
    for f in dataclasses.fields(trajectory):
        np.testing.assert_array_equal(
            getattr(trajectory, f.name), np.asarray(getattr(core_tr, f.name)), f.name
        )
    assert trajectory.segment.dtype.kind == "i" and trajectory.q.flags.c_contiguous


def test_result_fields(result):
    assert list(result.x) == [result.t_f, result.t_u, result.t_a]
    assert (result.J_t, result.J_e) == (result.best.J_t, result.best.J_e)
    assert result.uniform_share == result.best.uniform_share
    assert result.history.shape == (SMALL["iterations"] + 1,) and result.history_x.shape == (4, 3)
    assert result.history[-1] == result.fitness and list(result.history_x[-1]) == list(result.x)
    assert result.seed == 3 and result.threads == 1


def test_results_are_plain_data_that_pickle(evaluation, result, trajectory, timing):
    for obj in (evaluation, result, timing, evaluation.binding):
        back = pickle.loads(pickle.dumps(obj))
        assert type(back) is type(obj)
        assert json.dumps(back.to_dict()) == json.dumps(obj.to_dict())
    back = pickle.loads(pickle.dumps(trajectory))
    for f in dataclasses.fields(trajectory):
        np.testing.assert_array_equal(getattr(back, f.name), getattr(trajectory, f.name))
    assert repr(pickle.loads(pickle.dumps(result))) == repr(result)
    with pytest.raises(dataclasses.FrozenInstanceError):
        evaluation.J = 0.0
