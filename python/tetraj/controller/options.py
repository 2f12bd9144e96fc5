"""The export options and their checks (one place): formats, rates, servoj parameters, joint names.

These options have no C++ counterpart; a bad value raises ``tetraj.InputError`` (a ValueError) naming
the option, the value and what was expected.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from .. import _core
from ..install_hint import install_hint

#: Export formats: the FollowJointTrajectory goal (YAML), the rosbag2 MCAP bag, the URScript program,
#: the controller-rate CSV stream.
FORMATS = ("ros2", "ros2-bag", "urscript", "stream")

#: File (or, for ros2-bag, folder) names ``tetraj plan --export`` writes into its --out folder.
FILE_NAMES = {
    "ros2": "trajectory_goal.yaml",
    "ros2-bag": "trajectory_bag",
    "urscript": "trajectory.script",
    "stream": "stream.csv",
}

#: Default sample rate of each format [Hz]: a FollowJointTrajectory at 100 Hz (the controller splines
#: between points), servoj at the e-Series' 500 Hz, a stream at 250 Hz (KUKA RSI / ABB EGM: 4 ms).
DEFAULT_RATE = {"ros2": 100.0, "ros2-bag": 100.0, "urscript": 500.0, "stream": 250.0}

#: UR controller rates [Hz]: CB3 125 Hz, e-Series 500 Hz.
UR_RATES = (125.0, 500.0)

#: The ros2_control update rate assumed for a ROS 2 export when none is given [Hz] (the UR driver's).
ROS2_CONTROLLER_RATE = 500.0

#: The most samples per second an export accepts [Hz] (a controller runs at 1 kHz at most here).
MAX_RATE = 10000.0


def _error(text: str) -> Exception:
    return _core.InputError(text)


def parse_formats(text: str | list[str], option: str = "--export") -> list[str]:
    """``"ros2,urscript"`` (or a list) as a list of known formats, in the given order, without repeats."""
    names = text.split(",") if isinstance(text, str) else list(text)
    out: list[str] = []
    for name in (n.strip() for n in names):
        if name not in FORMATS:
            raise _error(f"{option}: unknown format {name!r}; expected one of {', '.join(FORMATS)}")
        if name not in out:
            out.append(name)
    if not out:
        raise _error(f"{option}: expected one or more of {', '.join(FORMATS)}, got nothing")
    return out


def check_rate(value: Any, option: str) -> float:
    """A rate [Hz]: a finite number, 0 < value <= MAX_RATE."""
    ok = isinstance(value, (int, float)) and not isinstance(value, bool)
    if not ok or not math.isfinite(value) or not 0.0 < value <= MAX_RATE:
        raise _error(f"{option}: expected a rate in Hz, 0 < rate <= {MAX_RATE:g}, got {value!r}")
    return float(value)


def ratio_of(rate: float, controller_rate: float, fmt: str) -> int:
    """The integer m with rate = controller_rate / m (the points are m controller cycles apart)."""
    m = round(controller_rate / rate)
    if m < 1 or abs(controller_rate / m - rate) > 1e-9 * rate:
        raise _error(
            f"--rate: {rate:g} Hz does not divide the controller rate {controller_rate:g} Hz ({fmt}: the "
            f"points must be a whole number of controller cycles apart; e.g. {controller_rate:g} or "
            f"{controller_rate / 2:g} Hz)"
        )
    return m


@dataclass(frozen=True)
class ExportOptions:
    """The resolved options of one export.

    Attributes
    ----------
    fmt : str
        One of :data:`FORMATS`.
    rate : float
        Sample rate of the exported points [Hz].
    controller_rate : float
        The rate at which the controller executes them [Hz] (the re-verification's period).
    lookahead_time, gain : float
        servoj's parameters (URScript): 0.03 ... 0.2 s and 100 ... 2000.
    digital_output : int or None
        URScript: the standard digital output set high over the seam, from t(s_seam_begin) to
        t(s_seam_end) (the process window; the whole path without leads), 0 ... 7, or None.
    movej_speed, movej_acceleration : float
        URScript: the movej to the first point [rad/s], [rad/s^2].
    """

    fmt: str
    rate: float
    controller_rate: float
    lookahead_time: float = 0.1
    gain: float = 300.0
    digital_output: int | None = None
    movej_speed: float = 0.25
    movej_acceleration: float = 0.5

    @property
    def period(self) -> float:
        """Sample period of the exported points [s]."""
        return 1.0 / self.rate

    @property
    def controller_period(self) -> float:
        """The controller's cycle [s]."""
        return 1.0 / self.controller_rate


def _in_range(value: Any, lo: float, hi: float, option: str, unit: str) -> float:
    ok = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
    if not ok or not lo <= value <= hi:
        raise _error(f"{option}: expected {lo:g} <= value <= {hi:g}{unit}, got {value!r}")
    return float(value)


def resolve_options(
    fmt: str,
    rate: float | None = None,
    controller_rate: float | None = None,
    lookahead_time: float = 0.1,
    gain: float = 300.0,
    digital_output: int | None = None,
    movej_speed: float = 0.25,
    movej_acceleration: float = 0.5,
) -> ExportOptions:
    """Check and complete the options of one export (defaults: :data:`DEFAULT_RATE`; the controller rate:
    the export rate for a stream, 500 Hz for URScript and ROS 2)."""
    parse_formats([fmt], "--format")
    rate = DEFAULT_RATE[fmt] if rate is None else check_rate(rate, "--rate")
    if controller_rate is None:
        controller_rate = {"stream": rate, "urscript": 500.0}.get(fmt, ROS2_CONTROLLER_RATE)
    controller_rate = check_rate(controller_rate, "--controller-rate")
    if fmt == "urscript":
        if controller_rate not in UR_RATES:
            raise _error(
                "--controller-rate: expected 125 (CB3) or 500 (e-Series) Hz for urscript, "
                f"got {controller_rate:g}"
            )
        ratio_of(rate, controller_rate, fmt)
    elif fmt == "stream":
        ratio_of(rate, controller_rate, fmt)
    if digital_output is not None and (
        isinstance(digital_output, bool)
        or not isinstance(digital_output, int)
        or not 0 <= digital_output <= 7
    ):
        raise _error(f"--digital-output: expected a standard digital output 0 ... 7, got {digital_output!r}")
    return ExportOptions(
        fmt=fmt,
        rate=rate,
        controller_rate=controller_rate,
        lookahead_time=_in_range(lookahead_time, 0.03, 0.2, "--lookahead-time", " s"),
        gain=_in_range(gain, 100.0, 2000.0, "--gain", ""),
        digital_output=digital_output,
        movej_speed=_in_range(movej_speed, 1e-3, 1.0, "--movej-speed", " rad/s"),
        movej_acceleration=_in_range(movej_acceleration, 1e-3, 2.0, "--movej-acceleration", " rad/s^2"),
    )


def require_rosbags() -> Any:
    """The ``rosbags`` package (the ros2-bag writer), or one clear error naming the extra to install."""
    try:
        import rosbags.rosbag2  # noqa: F401
        import rosbags.typesys  # noqa: F401
    except ImportError as e:
        raise _error(
            f"--format ros2-bag: needs the optional package rosbags ({install_hint('ros2')}); "
            f"import failed: {e}"
        ) from e
    import rosbags

    return rosbags
