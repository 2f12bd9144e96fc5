"""report.html (tetraj/html_report.py): what holds the speed down, and the page in a real headless browser.

The browser is Debian's chromium (scripts/run.sh installs it) driven by playwright (the test extra), opened
on a file URL with the network off: no console error, no request, a non-blank 3-D canvas, an animation
that moves the robot, and the summary numbers of result.json. A missing browser fails (never skips).
"""

from __future__ import annotations

import io
import json
import shutil
from types import SimpleNamespace

import numpy as np
import pytest
from tetraj.cli import main
from tetraj.html_report import box_bounds_held, limit_ratios, report_from_result, slow_places

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
#: WebGL without a GPU: chromium's software rasteriser.
CHROMIUM_ARGS = ["--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--no-sandbox"]


# ---- what holds the speed down (literal oracles) ----------------------------------------------


def test_limit_ratios_divide_by_the_limit_and_drop_unlimited_joints():
    traj = SimpleNamespace(tau=np.array([[2.0, -3.0]]), qd=np.array([[-0.5, 1.0]]), qdd=None)
    r = limit_ratios(traj, {"tau": [4.0, 6.0], "qd": [1.0, np.inf]})
    assert r["tau"].tolist() == [[0.5, 0.5]]
    assert r["qd"].tolist() == [[0.5, 0.0]]
    assert "qdd" not in r


def test_slow_places_are_the_peaks_of_the_stretches_above_the_threshold():
    s = np.arange(11) / 10
    traj = SimpleNamespace(s=s, t=2 * s)
    qd = np.array([0.1, 0.96, 0.99, 0.97, 0.2, 0.3, 0.2, 0.1, 0.95, 0.1, 0.1])
    tau = np.full(11, 0.5)
    tau[5] = 0.98  # a torque peak of joint 2 on its own
    places = slow_places(traj, {"qd": np.column_stack([qd, 0 * qd]), "tau": np.column_stack([0 * tau, tau])})
    assert [(p["limit"], p["ratio"], p["s"], p["t"]) for p in places] == [
        ("qd of joint 1", 0.99, 0.2, 0.4),
        ("tau of joint 2", 0.98, 0.5, 1.0),
        ("qd of joint 1", 0.95, 0.8, 1.6),
    ]
    assert (places[0]["s_from"], places[0]["s_to"]) == (0.1, 0.3)


def test_box_bounds_held_names_the_bounds_that_x_sits_on():
    pso = {"t_max": 20.0, "t_min": 0.001, "alpha1": 0.1, "alpha2": 0.8, "t_a_margin": 0.001, "t_b_min": 0.0}
    assert box_bounds_held([10.0, 8.0, 0.5], pso) == ["t_u = pso.alpha2 t_f"]
    assert box_bounds_held([20.0, 10.0, 0.999 * 5.0], pso) == [
        "t_f = pso.t_max",
        "t_a = (1 - pso.t_a_margin)(t_f - t_u)/2",
    ]
    assert box_bounds_held([10.0, 5.0, 1.0], pso) == []


# ---- the page in a browser ----------------------------------------------------------------------


@pytest.fixture(scope="module")
def browser():
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        yield b
        b.close()


@pytest.fixture(scope="module")
def paper_report(tmp_path_factory, paper_toml):
    out = tmp_path_factory.mktemp("report")
    assert main(["plan", str(paper_toml), "--out", str(out), "--no-plots", "--report"]) == 0
    return out


def _open(browser, html_file):
    """The page on a file URL, offline, with every console message and every request recorded."""
    ctx = browser.new_context(offline=True, viewport={"width": 1000, "height": 800})
    page = ctx.new_page()
    seen = SimpleNamespace(errors=[], requests=[])
    page.on("console", lambda m: seen.errors.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda e: seen.errors.append(str(e)))
    page.on("request", lambda r: seen.requests.append(r.url))
    page.goto(html_file.as_uri())
    page.wait_for_function("window.tetraj && window.tetraj.ready", timeout=25_000)
    return page, seen


def _canvas_is_drawn(page) -> bool:
    from PIL import Image

    page.locator("#viewer").scroll_into_view_if_needed()
    img = np.asarray(Image.open(io.BytesIO(page.locator("#viewer canvas").screenshot())).convert("RGB"))
    return img.std() > 10 and len(np.unique(img.reshape(-1, 3), axis=0)) > 100


def test_paper_report_in_a_headless_browser(browser, paper_report):
    page, seen = _open(browser, paper_report / "report.html")
    f0, pose0 = page.evaluate("[window.__f0 = window.tetraj.frame, window.__p0 = window.tetraj.pose(3)]")
    # the animation advances: the frame counter and link 3's pose change (the first frames of the
    # motion move the arm by little, so wait until link 3 has moved by more than 1e-6)
    moved = "window.tetraj.pose(3).some((v, i) => Math.abs(v - window.__p0[i]) > 1e-6)"
    page.wait_for_function(f"window.tetraj.frame !== window.__f0 && {moved}", timeout=20_000)
    f1, pose1 = page.evaluate("[window.tetraj.frame, window.tetraj.pose(3)]")
    assert f1 != f0 and not np.allclose(pose0, pose1, rtol=0, atol=1e-6)  # link 3 moved
    page.click("#play")  # pause: the frame stays
    f2 = page.evaluate("window.tetraj.frame")
    page.wait_for_timeout(300)
    assert page.evaluate("window.tetraj.frame") == f2
    assert page.locator("#viewer canvas").count() == 1
    assert _canvas_is_drawn(page)

    doc = json.loads((paper_report / "result.json").read_text())
    shown = {
        k: page.locator(f"td[data-key='{k}']").inner_text() for k in ("t_f", "t_u", "t_a", "J", "fitness")
    }
    for k, text in shown.items():
        assert float(text) == pytest.approx(doc["mean"][k], abs=5e-5), k
    assert float(page.locator("td[data-key='sd_max']").inner_text()) == pytest.approx(
        doc["mean"]["sd_max"], abs=5e-6
    )
    assert float(page.locator("td[data-key='binding_t']").inner_text()) == pytest.approx(
        doc["binding"]["t"], abs=5e-5
    )
    assert page.locator("td[data-key='binding']").inner_text() == doc["binding"]["label"]
    assert page.locator("td[data-key='feasible']").inner_text() == ("yes" if doc["feasible"] else "NO")
    # the limits are named in the legend of the utilisation charts
    assert "joint 1: qdd_max = 1.5 rad/s^2" in page.locator("svg.util-qdd").text_content()
    assert seen.errors == []
    assert seen.requests == [(paper_report / "report.html").as_uri()]


def test_ur5_report_shows_its_urdf_meshes(browser, repo_root, tmp_path):
    assert (
        main(["plan", str(repo_root / "examples" / "ur5_surface.toml"), "--out", str(tmp_path), "--no-plots"])
        == 0
    )
    # mesh_budget 0: the URDF's small <collision> meshes, a faster page than its <visual> ones
    report = report_from_result(tmp_path / "result.json", mesh_budget=0)
    page, seen = _open(browser, report)
    page.click("#play")  # pause: a still frame renders faster in the software rasteriser
    assert page.evaluate("window.tetraj.meshes()") == 7  # base + 6 links of ur5_robot.urdf
    assert _canvas_is_drawn(page)
    assert seen.errors == [] and seen.requests == [report.as_uri()]
