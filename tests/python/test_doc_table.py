"""The key tables of docs/configuration.md are the schema's, and the mirrored sections are the core's.

A schema or binding change without ``python -m tetraj.config.doc_table docs/configuration.md --write``
fails here with the diff, as a stale stub fails test_stubs.py.
"""

from __future__ import annotations

import difflib
from pathlib import Path

import pytest
from tetraj import _core
from tetraj.config import ConfigError, load_toml, resolve
from tetraj.config.doc_table import main, table, update
from tetraj.config.fields import _Enum, _Float, _Int
from tetraj.config.mirror import core_doc, mirror
from tetraj.config.schema import SCHEMA

PAGE = Path(__file__).resolve().parents[2] / "docs" / "configuration.md"


def test_the_page_holds_the_generated_tables():
    text = PAGE.read_text(encoding="utf-8")
    new = update(text)
    diff = "".join(
        difflib.unified_diff(text.splitlines(True), new.splitlines(True), "committed", "generated")
    )
    assert not diff, "run python -m tetraj.config.doc_table docs/configuration.md --write\n" + diff


def test_every_section_has_a_table_on_the_page():
    text = PAGE.read_text(encoding="utf-8")
    for section in SCHEMA:
        assert f"<!-- keys: {section} -->" in text, section


def test_mode_table_literally():
    # Written out: the defaults of the core's unset modes are 0 and the texts are the binding's.
    assert table("mode").splitlines() == [
        "| key | default | meaning |",
        "|---|---|---|",
        "| `mode.cruise_speed` | `0` | required cruise (uniform-section) tool speed [m/s]; 0: free "
        "(chosen by the optimiser) |",
        "| `mode.total_time` | `0` | fixed total time t_f [s]; 0: free (the search runs over t_u, t_a "
        "only when set) |",
        '| `mode.uniform` | `"shares"` (core) | what the uniform section covers: shares or seam; one of '
        '`"shares"`, `"seam"` |',
    ]


def test_pso_rows_show_the_core_defaults_and_choices():
    rows = table("pso").splitlines()
    assert "| `pso.swarm_size` | `50` (core) | particles m |" in rows
    # (not given, t_max is derived from the path and the mode: docs/modes.md)
    assert (
        "| `pso.t_max` | none | largest motion time [s]; not given: 20 s, raised to fit mode.total_time and "
        "mode.cruise_speed |" in rows
    )
    assert (
        '| `pso.bounds` | `"clamp"` (core) | bound handling; one of `"clamp"`, `"reflect"`, `"fraction"` |'
        in rows
    )


def test_mirrored_fields_take_type_default_and_doc_from_the_core():
    ik = SCHEMA["ik"]
    assert isinstance(ik["ds"], _Float) and ik["ds"].doc == "node spacing of the IK grid [m]"
    assert isinstance(ik["max_iterations"], _Int) and ik["max_iterations"].doc == "Newton iterations per node"
    assert isinstance(ik["task"], _Enum) and ik["task"].choices == ("pose", "tool_axis")
    assert ik["ds"].default_value({}) == _core.IkOptions().ds == 0.001
    seed = SCHEMA["pso"]["seed"]
    assert isinstance(seed, _Int) and seed.lo == 0 and seed.type_max == 2**64 - 1
    assert core_doc("TimingBox", "alpha2") == "t_u < alpha2 t_f"


def test_a_core_change_reaches_the_schema(monkeypatch):
    # The default is read from the core when a key is resolved, not copied into the schema.
    field = mirror("ProblemOptions", "w1")["w1"]
    monkeypatch.setattr(_core, "ProblemOptions", lambda: type("P", (), {"w1": 3.5})())
    assert field.default_value({}) == 3.5


def test_mirrored_keys_still_check_types():
    cfg = load_toml(PAGE.parents[1] / "examples" / "paper.toml")
    cfg.setdefault("pso", {})["swarm_size"] = "many"
    with pytest.raises(ConfigError, match=r"^pso\.swarm_size: expected an integer, got 'many'"):
        resolve(cfg)


def test_check_mode_of_the_command(tmp_path, capsys):
    page = tmp_path / "configuration.md"
    page.write_text("x\n<!-- keys: mode -->\nstale\n<!-- /keys -->\ny\n", encoding="utf-8")
    assert main([str(page)]) == 1
    assert "differ from the schema" in capsys.readouterr().err
    assert main([str(page), "--write"]) == 0
    assert (
        page.read_text(encoding="utf-8") == "x\n<!-- keys: mode -->\n" + table("mode") + "<!-- /keys -->\ny\n"
    )
    assert main([str(page)]) == 0
