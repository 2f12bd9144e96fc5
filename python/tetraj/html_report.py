"""``report.html``: one self-contained page that shows a plan (``tetraj plan --report``, ``tetraj report``).

The page opens from disk with no network: its script, the 3-D viewer (the MeshCat viewer's JavaScript
bundle, which ships in the ``meshcat`` wheel and brings three.js) and the robot's meshes are all inside the
file. It shows the summary (the Table IV row of every run, the binding constraint and where, the cruise
speed, the uniform share, the timing by phase), the configuration, "why does it slow here" (the limit
ratio along the path and the places where a limit or a bound of the box holds the speed down), the limit
utilisation over time (value / limit per joint) and the robot moving along the path.

Every pose of the animation comes from the core's kinematics (``RobotSolver.link_pose`` and ``fk``, and for
a URDF link fixed to the chain the core's own chain to that link); this module only places the meshes that
the URDF attaches to those frames. See docs/report.md.
"""

from __future__ import annotations

import base64
import gzip
import html
import json
import math
import re
from importlib.resources import files
from importlib.util import find_spec
from pathlib import Path
from typing import Any

import numpy as np

from . import _core
from .compare import MissingDependencyError
from .config.urdf import urdf_file
from .install_hint import install_hint
from .problem import Problem
from .results import ALL_QUANTITIES, UNITS, to_plain

__all__ = [
    "write_report",
    "report_from_result",
    "require_viewer",
    "limit_ratios",
    "slow_places",
    "box_bounds_held",
]

#: Animation frames per second of the 3-D view (the trajectory is decimated to it).
FPS = 30
#: A limit ratio at or above this holds the speed down ("why does it slow here").
HOLD_RATIO = 0.95
#: The most compressed mesh bytes taken from the URDF's <visual> meshes; beyond, its <collision> meshes.
MESH_BUDGET = 8_000_000
#: Points of a curve in the utilisation charts (a chart is ~800 px wide).
CHART_POINTS = 800

_LIMIT_KEYS = {"tau": "tau_max", "qd": "qd_max", "qdd": "qdd_max", "qddd": "jerk_max"}


# ----------------------------------------------------------------------------------------------
# What holds the speed down
# ----------------------------------------------------------------------------------------------


def limit_ratios(traj: Any, limits: dict) -> dict[str, np.ndarray]:
    """|value| / limit per sample and joint (samples x joints) for every limited quantity of ``traj``."""
    out = {}
    for q in ALL_QUANTITIES:
        values = getattr(traj, q, None)
        if values is None or q not in limits:
            continue
        lim = np.asarray(limits[q], dtype=float)
        with np.errstate(divide="ignore", invalid="ignore"):
            r = np.abs(np.asarray(values, dtype=float)) / lim
        out[q] = np.where(np.isfinite(r), r, 0.0)
    return out


def _largest(ratios: dict[str, np.ndarray]) -> tuple[np.ndarray, list[str]]:
    """The largest ratio at every sample and the label of the (quantity, joint) that has it."""
    names, columns = [], []
    for q, r in ratios.items():
        for j in range(r.shape[1]):
            names.append(f"{q} of joint {j + 1}")
            columns.append(r[:, j])
    stack = np.column_stack(columns)
    which = np.argmax(stack, axis=1)
    return stack[np.arange(stack.shape[0]), which], [names[k] for k in which]


def slow_places(traj: Any, ratios: dict[str, np.ndarray], hold: float = HOLD_RATIO) -> list[dict]:
    """The stretches of the trajectory where the largest limit ratio is >= ``hold``: for each, the
    (quantity, joint) at its peak, the peak ratio and the s [m] and t [s] of the peak, and the s range."""
    peak, label = _largest(ratios)
    above = peak >= hold
    places, k, m = [], 0, len(peak)
    while k < m:
        if not above[k]:
            k += 1
            continue
        end = k
        while end + 1 < m and above[end + 1]:
            end += 1
        top = k + int(np.argmax(peak[k : end + 1]))
        places.append(
            {
                "limit": label[top],
                "ratio": float(peak[top]),
                "s": float(traj.s[top]),
                "t": float(traj.t[top]),
                "s_from": float(traj.s[k]),
                "s_to": float(traj.s[end]),
            }
        )
        k = end + 1
    return sorted(places, key=lambda p: -p["ratio"])


def box_bounds_held(x: Any, pso: dict, rel: float = 1e-6) -> list[str]:
    """The bounds of the optimiser's box (docs/configuration.md) that the timing x sits on."""
    t_f, t_u, t_a = (float(v) for v in x)
    bounds = [
        ("t_f = pso.t_max", t_f, pso["t_max"]),
        ("t_f = pso.t_min", t_f, pso["t_min"]),
        ("t_u = pso.alpha1 t_f", t_u, pso["alpha1"] * t_f),
        ("t_u = pso.alpha2 t_f", t_u, pso["alpha2"] * t_f),
        ("t_a = (1 - pso.t_a_margin)(t_f - t_u)/2", t_a, (1 - pso["t_a_margin"]) * (t_f - t_u) / 2),
    ]
    if pso.get("t_b_min", 0.0) > 0:
        bounds.append(("t_b = pso.t_b_min", (t_f - t_u) / 2 - t_a, pso["t_b_min"]))
    return [name for name, v, b in bounds if abs(v - b) <= rel * max(abs(b), 1e-12)]


# ----------------------------------------------------------------------------------------------
# Robot geometry: link frames from the core, meshes from the URDF
# ----------------------------------------------------------------------------------------------


def _urdf_path(robot_cfg: dict) -> Path | None:
    if not robot_cfg.get("urdf"):
        return None
    return Path(urdf_file(robot_cfg["urdf"], robot_cfg.get("urdf_package")))


def _resolve_mesh(filename: str, urdf: Path) -> Path | None:
    """A mesh file of a URDF: package://NAME/rest is looked up beside the URDF's folders (the data folder
    of the package that holds the URDF), a relative path beside the URDF."""
    if filename.startswith("file://"):
        return Path(filename[7:])
    if filename.startswith("package://"):
        rest = filename[len("package://") :].split("/", 1)[1]
        for parent in urdf.parents:
            if (parent / rest).is_file():
                return parent / rest
        return None
    return urdf.parent / filename


def _origin(el: Any) -> np.ndarray:
    """The 4x4 transform of a URDF <origin> (identity without one); the rotation from the core's rpy."""
    m = np.eye(4)
    o = el.find("origin") if el is not None else None
    if o is not None:
        m[:3, 3] = [float(v) for v in o.get("xyz", "0 0 0").split()]
        m[:3, :3] = np.asarray(_core.rpy(*[float(v) for v in o.get("rpy", "0 0 0").split()]))
    return m


def _visual_shapes(link: Any, kind: str, urdf: Path) -> list[dict]:
    """The shapes of a URDF link's <visual> (or <collision>) elements: meshes with their file, primitives."""
    shapes = []
    for el in link.findall(kind):
        g = el.find("geometry")
        if g is None or len(g) == 0:
            continue
        geo, m = g[0], _origin(el)
        if geo.tag == "mesh":
            f = _resolve_mesh(geo.get("filename", ""), urdf)
            if f is None or f.suffix.lower() not in (".stl", ".dae") or not f.is_file():
                continue
            scale = [float(v) for v in geo.get("scale", "1 1 1").split()]
            m = m @ np.diag([*scale, 1.0])
            shapes.append({"kind": "mesh", "format": f.suffix.lower()[1:], "file": f, "matrix": m})
        elif geo.tag in ("box", "cylinder", "sphere"):
            dims = {
                k: float(v) if k != "size" else [float(x) for x in v.split()] for k, v in geo.attrib.items()
            }
            shapes.append({"kind": geo.tag, "dims": dims, "matrix": m})
    return shapes


def _urdf_links(urdf: Path, robot_cfg: dict, chain_joints: list[str]) -> list[dict]:
    """The URDF links with shapes that move with the chain: each with the index of the core's link frame
    it is fixed to and its pose in that frame (from the core's chain to the link, ``spec.tool``)."""
    import xml.etree.ElementTree as ET

    root = ET.parse(urdf).getroot()
    out = []
    for link in root.findall("link"):
        name = link.get("name")
        try:
            chain = _core.robot_from_urdf_file(
                str(urdf), _core.UrdfOptions(base_link=robot_cfg["base_link"], tip_link=name)
            )
        except Exception:  # not behind the base link, or behind a joint the core does not model
            continue
        joints = list(chain.joint_names)
        if joints != chain_joints[: len(joints)]:
            continue  # a branch off the chain (e.g. the fingers)
        offset = chain.spec.tool.matrix() if len(joints) else np.eye(4)
        out.append({"name": name, "frame": len(joints), "offset": offset, "link": link})
    return out


def _base_only_links(urdf: Path, robot_cfg: dict) -> list[dict]:
    """The base link itself (the core's chain to it has no joint and is refused)."""
    import xml.etree.ElementTree as ET

    root = ET.parse(urdf).getroot()
    for link in root.findall("link"):
        if link.get("name") == robot_cfg["base_link"]:
            return [{"name": link.get("name"), "frame": 0, "offset": np.eye(4), "link": link}]
    return []


def _mesh_payload(links: list[dict], urdf: Path, budget: int) -> tuple[list[dict], str]:
    """The shapes of every link, with gzip + base64 mesh bytes: the <visual> meshes, or the <collision>
    meshes when the visual ones exceed ``budget`` compressed bytes."""
    cache: dict[Path, str] = {}

    def pack(kind: str) -> tuple[list[dict], int]:
        shapes, size = [], 0
        for i, lk in enumerate(links):
            for sh in _visual_shapes(lk["link"], kind, urdf):
                entry = {"body": i, "kind": sh["kind"], "matrix": _colmajor(lk["offset"] @ sh["matrix"])}
                if sh["kind"] == "mesh":
                    if sh["file"] not in cache:
                        cache[sh["file"]] = base64.b64encode(
                            gzip.compress(sh["file"].read_bytes(), 6)
                        ).decode()
                    entry.update(format=sh["format"], data=cache[sh["file"]])
                    size += len(cache[sh["file"]])
                else:
                    entry["dims"] = sh["dims"]
                shapes.append(entry)
        return shapes, size

    shapes, size = pack("visual")
    if size > budget:
        cache.clear()
        shapes, _ = pack("collision")
        return shapes, "collision"
    return shapes, "visual"


def _colmajor(m: np.ndarray) -> list[float]:
    return [float(v) for v in np.asarray(m).T.reshape(-1)]


def _stick_shapes(solver: Any, q0: np.ndarray, n: int) -> list[dict]:
    """A D-H (or mesh-less) robot as sticks: a short cylinder along each joint's z axis in its link frame,
    and a cylinder from each link frame's origin to the next one and to the tool point. The next origin
    is fixed in frame i (modified D-H: (a, 0, 0) + RotX(alpha)(0, 0, d); general joints: the origin's p),
    so the sizes read at q0 hold for every q."""
    poses = [solver.link_pose(q0, i).matrix() for i in range(n + 1)] + [solver.fk(q0).matrix()]
    reach = max(np.linalg.norm(p[:3, 3]) for p in poses) or 1.0
    radius = 0.025 * reach
    shapes = [
        {"body": i, "kind": "joint", "dims": {"radius": 1.4 * radius, "length": 5 * radius}}
        for i in range(1, n + 1)
    ]
    for i in range(n + 1):
        tip = (np.linalg.inv(poses[i]) @ poses[i + 1][:, 3])[:3]
        if np.linalg.norm(tip) > 1e-9:
            shapes.append({"body": i, "kind": "stick", "to": tip.tolist(), "dims": {"radius": radius}})
    return shapes


def _bodies(problem: Any, budget: int) -> tuple[list[dict], list[dict], str]:
    """The moving bodies (index of the core link frame, pose in it) and their shapes, and the source."""
    cfg = problem.config["robot"]
    urdf = _urdf_path(cfg)
    n = problem.dof
    if urdf is not None:
        chain_joints = list(
            _core.robot_from_urdf_file(
                str(urdf), _core.UrdfOptions(base_link=cfg["base_link"], tip_link=cfg["tip_link"])
            ).joint_names
        )
        links = _base_only_links(urdf, cfg) + _urdf_links(urdf, cfg, chain_joints)
        shapes, kind = _mesh_payload(links, urdf, budget)
        if shapes:
            bodies = [{"name": lk["name"], "frame": lk["frame"]} for lk in links]
            return bodies, shapes, f"URDF {kind} meshes of {urdf.name}"
    solver = _core.RobotSolver(problem.robot)
    q0 = np.asarray(problem.config["ik"]["seed"], dtype=float)
    bodies = [{"name": f"link {i}", "frame": i} for i in range(n + 1)]
    return bodies, _stick_shapes(solver, q0, n), "cylinders between the link frames (no meshes)"


def _animation(problem: Any, traj: Any, bodies: list[dict], fps: int) -> dict:
    """Per animation frame: the column-major pose of every body's core link frame and of the tool."""
    t = np.asarray(traj.t)
    times = np.arange(0.0, t[-1], 1.0 / fps)
    times = np.append(times, t[-1])
    idx = np.clip(np.searchsorted(t, times), 0, len(t) - 1)
    solver = _core.RobotSolver(problem.robot)
    frames = sorted({b["frame"] for b in bodies})
    poses, tool = [], []
    for k in idx:
        q = np.asarray(traj.q[k], dtype=float)
        poses.append([_colmajor(solver.link_pose(q, i).matrix()) for i in frames])
        tool.append(_colmajor(solver.fk(q).matrix()))
    arr = np.asarray(poses, dtype=np.float32)  # frames x link frames x 16
    return {
        "t": [float(v) for v in t[idx]],
        "q": np.asarray(traj.q)[idx].round(6).tolist(),
        "link_frames": frames,
        "poses": base64.b64encode(arr.tobytes()).decode(),
        "tool": base64.b64encode(np.asarray(tool, dtype=np.float32).tobytes()).decode(),
    }


# ----------------------------------------------------------------------------------------------
# The page
# ----------------------------------------------------------------------------------------------

_COLOURS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f"]


def _decimate(x: np.ndarray, y: np.ndarray, points: int = CHART_POINTS) -> tuple[np.ndarray, np.ndarray]:
    """At most ~2 * points vertices: the min and max of y in each of ``points`` bins (peaks are kept)."""
    if len(x) <= 2 * points:
        return x, y
    edges = np.linspace(0, len(x), points + 1).astype(int)
    xs, ys = [], []
    for a, b in zip(edges[:-1], edges[1:]):
        lo, hi = a + int(np.argmin(y[a:b])), a + int(np.argmax(y[a:b]))
        for k in sorted({lo, hi}):
            xs.append(x[k])
            ys.append(y[k])
    return np.asarray(xs), np.asarray(ys)


def _svg_chart(x: np.ndarray, series: list[tuple[str, np.ndarray]], xlabel: str, marks=(), cls="") -> str:
    """A line chart of ratios (value / limit) with the limit line at 1 and a legend; ``marks``: (x, label)."""
    w, h, left, right, top, bottom = 820, 260, 55, 200, 12, 38
    ymax = max(1.05, *(float(np.max(y)) * 1.05 for _, y in series))
    x0, x1 = float(x[0]), float(x[-1]) if x[-1] > x[0] else float(x[0]) + 1.0

    def px(v):
        return left + (v - x0) / (x1 - x0) * (w - left - right)

    def py(v):
        return top + (1.0 - v / ymax) * (h - top - bottom)

    parts = [f'<svg class="chart {cls}" viewBox="0 0 {w} {h}" width="{w}" height="{h}">']
    for v in np.linspace(0, ymax, 5):
        parts.append(f'<line x1="{left}" x2="{w - right}" y1="{py(v):.1f}" y2="{py(v):.1f}" class="grid"/>')
        parts.append(f'<text x="{left - 6}" y="{py(v) + 4:.1f}" text-anchor="end">{v:.2f}</text>')
    for v in np.linspace(x0, x1, 6):
        parts.append(f'<text x="{px(v):.1f}" y="{h - bottom + 16}" text-anchor="middle">{v:.3g}</text>')
    parts.append(f'<text x="{(left + w - right) / 2}" y="{h - 4}" text-anchor="middle">{xlabel}</text>')
    parts.append(f'<line x1="{left}" x2="{w - right}" y1="{py(1):.1f}" y2="{py(1):.1f}" class="limit"/>')
    for i, (name, y) in enumerate(series):
        xs, ys = _decimate(np.asarray(x), np.asarray(y))
        pts = " ".join(f"{px(a):.1f},{py(b):.1f}" for a, b in zip(xs, ys))
        c = _COLOURS[i % len(_COLOURS)]
        parts.append(f'<polyline fill="none" stroke="{c}" stroke-width="1.5" points="{pts}"/>')
        ly = top + 14 + 16 * i
        parts.append(
            f'<line x1="{w - right + 10}" x2="{w - right + 28}" y1="{ly - 4}" y2="{ly - 4}" '
            f'stroke="{c}" stroke-width="2"/>'
        )
        parts.append(f'<text x="{w - right + 32}" y="{ly}" class="legend">{html.escape(name)}</text>')
    ly = top + 14 + 16 * len(series)
    parts.append(
        f'<line x1="{w - right + 10}" x2="{w - right + 28}" y1="{ly - 4}" y2="{ly - 4}" class="limit"/>'
    )
    parts.append(f'<text x="{w - right + 32}" y="{ly}" class="legend">limit (ratio 1)</text>')
    for v, label in marks:
        parts.append(
            f'<line x1="{px(v):.1f}" x2="{px(v):.1f}" y1="{top}" y2="{h - bottom}" class="mark"/>'
            f'<text x="{px(v) + 3:.1f}" y="{top + 10}" class="legend">{html.escape(label)}</text>'
        )
    parts.append("</svg>")
    return "".join(parts)


def _utilisation(traj: Any, ratios: dict, limits: dict, binding: dict) -> str:
    """One chart per quantity: value / limit per joint over time, the limits named in the legend."""
    out = []
    t = np.asarray(traj.t)
    for q, r in ratios.items():
        lim = np.asarray(limits[q], dtype=float)
        series = [
            (f"joint {j + 1}: {_LIMIT_KEYS[q]} = {lim[j]:.4g} {UNITS[q]}", r[:, j]) for j in range(r.shape[1])
        ]
        marks = [(binding["t"], "binding")] if binding.get("quantity") == q else []
        out.append(f"<h3>|{q}| / {_LIMIT_KEYS[q]}</h3>" + _svg_chart(t, series, "t [s]", marks, f"util-{q}"))
    return "\n".join(out)


def _why_slow(traj: Any, ratios: dict, places: list[dict], box: list[str]) -> str:
    peak, _ = _largest(ratios)
    marks = [(p["s"], f"{i + 1}") for i, p in enumerate(places[:9])]
    chart = _svg_chart(np.asarray(traj.s), [("largest limit ratio", peak)], "s [m]", marks, "why-slow")
    rows = "".join(
        f'<tr class="slow"><td>{i + 1}</td><td>{html.escape(p["limit"])}</td><td>{p["ratio"]:.4f}</td>'
        f"<td>{p['s']:.4f}</td><td>{p['t']:.4f}</td><td>{p['s_from']:.4f} – {p['s_to']:.4f}</td></tr>"
        for i, p in enumerate(places)
    )
    box_rows = "".join(f'<tr class="box"><td>box</td><td colspan="5">{html.escape(b)}</td></tr>' for b in box)
    none = "" if places or box else f"<p>No limit reaches {HOLD_RATIO} of itself and no bound is held.</p>"
    return (
        f"{chart}<p>Where a limit (ratio &ge; {HOLD_RATIO}) or a bound of the optimiser's box holds the "
        "speed "
        "down; the 3-D path below is coloured by the same ratio (blue 0, red 1).</p>"
        '<table id="slow-places"><tr><th>#</th><th>limit</th><th>ratio</th><th>s [m]</th><th>t [s]</th>'
        f"<th>s range [m]</th></tr>{rows}{box_rows}</table>{none}"
    )


def _num(key: str, value: Any, digits: int = 4) -> str:
    text = "-" if value is None or not math.isfinite(float(value)) else f"{float(value):.{digits}f}"
    return f'<td data-key="{key}" data-value="{html.escape(json.dumps(value))}">{text}</td>'


def _summary(doc: dict, robot: str) -> str:
    mean, ver, b = doc["mean"], doc["verification"], doc["binding"]
    keys = ("t_f", "t_u", "t_a", "t_b", "J_t", "J_e", "J", "fitness", "penalty")
    head = "".join(f"<th>{k}</th>" for k in ("run", "seed", *keys, "feasible"))
    runs = "".join(
        f"<tr><td>{i + 1}</td><td>{r['seed']}</td>"
        + "".join(f"<td>{r[k]:.4f}</td>" if k in r else "<td>-</td>" for k in keys)
        + f"<td>{'yes' if r['feasible'] else 'NO'}</td></tr>"
        for i, r in enumerate(doc["runs"])
    )
    mean_row = "<tr class='mean'><td>mean</td><td></td>" + "".join(_num(k, mean[k]) for k in keys)
    mean_row += f"<td data-key='feasible'>{'yes' if doc['feasible'] else 'NO'}</td></tr>"
    share = mean.get("uniform_share")
    phases = doc.get("timings", {})
    phase_text = ", ".join(f"{k} {v:.3f} s" for k, v in phases.items())
    facts = (
        "<table id='facts'>"
        f"<tr><th>robot</th><td>{html.escape(robot)}</td></tr>"
        f"<tr><th>feasible (mean and dense verification)</th><td data-key='feasible2'>"
        f"{'yes' if doc['feasible'] else 'NO'}</td></tr>"
        f"<tr><th>binding constraint</th><td data-key='binding'>{html.escape(b['label'])}</td></tr>"
        f"<tr><th>binding ratio</th>{_num('binding_ratio', b['ratio'], 6)}</tr>"
        f"<tr><th>where: t [s], s [m], segment</th>{_num('binding_t', b['t'])}{_num('binding_s', b['s'])}"
        f"<td>{b['segment'] + 1}</td></tr>"
        f"<tr><th>cruise speed [m/s]</th>{_num('sd_max', mean['sd_max'], 5)}</tr>"
        f"<tr><th>uniform share of the path</th>{_num('uniform_share', share)}</tr>"
        f"<tr><th>motion: accelerate t_a, uniform t_u, decelerate t_f - t_u - t_a [s]</th>"
        f"{_num('t_a2', mean['t_a'])}{_num('t_u2', mean['t_u'])}"
        f"{_num('t_dec', mean['t_f'] - mean['t_u'] - mean['t_a'])}</tr>"
        f"<tr><th>verification</th><td>{ver['mode']}, {ver['samples']} samples</td></tr>"
        f"<tr><th>time by phase of the command</th><td>{html.escape(phase_text)}</td></tr>"
        "</table>"
    )
    # a row of one value spans the three columns of the rows of three (where, motion)
    facts = re.sub(r"(</th>)<td((?:(?!<td).)*</tr>)", r"\1<td colspan='3'\2", facts)
    return f"<table id='runs'><tr>{head}</tr>{runs}{mean_row}</table>{facts}"


_CSS = """
body{font-family:system-ui,sans-serif;margin:1.5em auto;max-width:1100px;color:#222}
table{border-collapse:collapse;margin:.6em 0}td,th{border:1px solid #ccc;padding:2px 8px;text-align:right}
th{background:#f2f2f2}#facts th{text-align:left}tr.mean td{font-weight:bold}
svg.chart text{font-size:11px}svg.chart .grid{stroke:#eee}svg.chart .limit{stroke:#c00;stroke-dasharray:6 4}
svg.chart .mark{stroke:#808;stroke-dasharray:2 3}
#viewer{position:relative;width:100%;height:560px;border:1px solid #ccc}
pre{background:#f7f7f7;padding:.6em;overflow:auto;max-height:24em}
"""


def require_viewer() -> Path:
    """The MeshCat viewer's bundle (three.js inside) in the installed ``meshcat`` wheel (not imported);
    MissingDependencyError when meshcat is not installed."""
    spec = find_spec("meshcat")  # locates the package, does not import it
    if spec is None or not spec.submodule_search_locations:
        raise MissingDependencyError(
            "report.html needs the 3-D viewer of the PyPI package meshcat: " + install_hint("report")
        )
    return Path(spec.submodule_search_locations[0]) / "viewer" / "dist" / "main.min.js"


def _viewer_js() -> str:
    return require_viewer().read_text()


def _scene(problem: Any, traj: Any, ratios: dict, places: list[dict], binding: dict, fps: int, budget: int):
    bodies, shapes, source = _bodies(problem, budget)
    anim = _animation(problem, traj, bodies, fps)
    peak, _ = _largest(ratios)
    keep = np.unique(np.linspace(0, len(peak) - 1, min(len(peak), 2000)).astype(int))
    pos = np.asarray(traj.tool_position)
    t = np.asarray(traj.t)

    def at(time: float) -> list[float]:
        return pos[min(int(np.searchsorted(t, time)), len(t) - 1)].tolist()

    marks = [{"position": at(p["t"]), "binding": False} for p in places[:20]]
    marks.append({"position": at(binding["t"]), "binding": True})
    lo, hi = pos.min(axis=0), pos.max(axis=0)
    reach = max(float(np.linalg.norm(hi - lo)), float(np.max(np.linalg.norm(pos, axis=1))), 0.2)
    scene = {
        "bodies": bodies,
        "shapes": shapes,
        "anim": anim,
        "fps": fps,
        "tool_axes": 0.08 * reach,
        "path": {"position": pos[keep].round(5).tolist(), "ratio": peak[keep].round(4).tolist()},
        "marks": marks,
        "view": {"centre": ((lo + hi) / 2 * 0.6).tolist(), "distance": 0.8 * reach},
    }
    return scene, source


def write_report(
    problem: Any, doc: dict, out: str | Path, traj: Any = None, fps: int = FPS, mesh_budget: int = MESH_BUDGET
) -> Path:
    """Write the self-contained ``report.html`` of a plan.

    Parameters
    ----------
    problem : tetraj.Problem
        The problem that was planned.
    doc : dict
        The plan's result document (what ``tetraj plan`` writes to result.json; ``doc["mean"]["x"]``).
    out : path
        The HTML file to write.
    traj : tetraj.Trajectory, optional
        The trajectory of the mean x (default: sampled at ``output.rate``, direct mode).
    fps : int
        Animation frames per second of the 3-D view.
    mesh_budget : int
        The most compressed bytes of <visual> meshes embedded; beyond, the <collision> meshes.
    """
    x = doc["mean"]["x"]
    if traj is None:
        traj = problem.sample(*x, dt=1.0 / problem.output_rate, mode="direct")
    limits = dict(problem.limits)
    ratios = limit_ratios(traj, limits)
    places = slow_places(traj, ratios)
    box = box_bounds_held(x, problem.config["pso"])
    cfg = problem.config
    robot = f"{cfg['robot']['name']} ({problem.dof} joints)"
    scene, source = _scene(problem, traj, ratios, places, doc["binding"], fps, mesh_budget)
    title = f"tetraj plan: {cfg['robot']['name']}, {doc.get('config_file') or 'configuration'}"
    page = "".join(
        [
            f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>{html.escape(title)}</title>",
            f"<style>{_CSS}</style></head><body><h1>{html.escape(title)}</h1>",
            f"<h2>Summary</h2>{_summary(doc, robot)}",
            f"<h2>Why does it slow here?</h2>{_why_slow(traj, ratios, places, box)}",
            f"<h2>Limit utilisation over time</h2>{_utilisation(traj, ratios, limits, doc['binding'])}",
            f"<h2>The robot along the path</h2><p>{html.escape(source)}; the path coloured by the largest "
            "limit ratio (blue 0, red 1), the places that hold the speed down in red, the binding point in "
            "magenta, the tool frame as axes (x red, y green, z blue).</p>",
            "<div><button id='play'>pause</button> <input id='slider' type='range' min='0' value='0' "
            "style='width:60%'> <span id='clock'></span></div><div id='viewer'></div>",
            "<h2>Configuration</h2><pre id='config'>",
            html.escape(json.dumps(to_plain(cfg, strict=True), indent=2)),
            "</pre>",
            "<script id='tetraj-result' type='application/json'>",
            _script_json({k: doc[k] for k in ("mean", "binding", "feasible") if k in doc}),
            "</script><script id='tetraj-scene' type='application/json'>",
            _script_json(scene),
            "</script><script>",
            _viewer_js(),
            "</script><script>",
            files(__package__).joinpath("html_report.js").read_text(),
            "</script></body></html>",
        ]
    )
    out = Path(out)
    out.write_text(page, encoding="utf-8")
    return out


def _script_json(value: Any) -> str:
    """JSON safe inside a <script> element."""
    return json.dumps(to_plain(value, strict=True), allow_nan=False).replace("</", "<\\/")


def report_from_result(result_json: str | Path, out: str | Path | None = None, **options: Any) -> Path:
    """``tetraj report DIR/result.json``: the report of a written plan, beside it (``DIR/report.html``);
    ``options`` go to :func:`write_report` (fps, mesh_budget)."""
    path = Path(result_json)
    doc = json.loads(path.read_text())
    problem = Problem(doc["config"], source=doc.get("config_file"))
    return write_report(problem, doc, out or path.with_name("report.html"), **options)
