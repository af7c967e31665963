"""The teleop's status line and joystick mapping: pure, no ROS, time passed in.

:class:`StatusBoard` keeps the latest value of each thing the operator should see (the
scales and the commands sent, from the teleop itself; the base tilt, both margins, the
monitor's state, the predicted time to tip and the guard's action, from their topics) with
the time it arrived, and :meth:`StatusBoard.line` renders them on one line. A value older than
``stale_after`` seconds is shown as ``?``, one never received as ``-``, so a silent monitor is
visible at a glance. A latched value (the monitor's state changes rarely and is sent once per
change) stays fresh while its source shows it is alive: :meth:`StatusBoard.heartbeat` (the
teleop beats ``monitor`` on each margin the monitor publishes and on each of its
``/diagnostics`` statuses, which come every diagnostic period even when it has no input), so
a quiet monitor reads its state and a silent one reads ``?``. :func:`in_place` wraps the line
for a terminal: carriage return, the line, erase to the end of the line (the line updates in
place, as ``top`` does).

:class:`JoyMapper` is the joystick mode (``sensor_msgs/Joy``), in the manner of
``teleop_twist_joy``: the commands follow three axes (boom, stick, swing) only while the
deadman (enable) button is
held, the turbo button selects the full-scale factors, and releasing the deadman sends one
zero command and then nothing (so the joystick does not fight another command source).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

FIELDS = ("tilt", "front_margin", "rear_margin", "monitor", "time_to_tip", "guard",
          "guard_scaling")


@dataclass
class StatusBoard:
    """Latest values and their arrival times (s, any monotonic origin)."""

    stale_after: float = 1.0
    values: dict[str, Any] = field(default_factory=dict)
    stamps: dict[str, float] = field(default_factory=dict)
    alive_until: dict[str, float] = field(default_factory=dict)

    def update(self, name: str, value: Any, now: float) -> None:
        """Record ``value`` for ``name`` (one of :data:`FIELDS`) received at ``now``."""
        if name not in FIELDS:
            raise KeyError(f"status field {name!r}: expected one of {', '.join(FIELDS)}")
        self.values[name] = value
        self.stamps[name] = now

    def heartbeat(self, name: str, now: float, window: float | None = None) -> None:
        """``name``'s source is alive at ``now``: its value stays fresh for ``window`` s more.

        ``window`` defaults to ``stale_after``; a source that beats once per period
        ``P`` needs a window of a few ``P`` (the teleop gives the monitor's /diagnostics 3).
        """
        if name not in FIELDS:
            raise KeyError(f"status field {name!r}: expected one of {', '.join(FIELDS)}")
        until = now + (self.stale_after if window is None else window)
        self.alive_until[name] = max(self.alive_until.get(name, until), until)

    def _get(self, name: str, now: float) -> tuple[Any, str]:
        """(value, flag): flag ``""`` fresh, ``"?"`` stale, ``"-"`` never received."""
        if name not in self.values:
            return None, "-"
        if (now - self.stamps[name] > self.stale_after
                and now > self.alive_until.get(name, -math.inf)):
            return self.values[name], "?"
        return self.values[name], ""

    def line(self, now: float, *, boom_scale: float, stick_scale: float, boom: float,
             stick: float, swing_scale: float, swing: float, mode: str = "keys",
             deadman: bool | None = None) -> str:
        """The status line at ``now``: scales, commands sent, then the machine's state.

        b boom, s stick, w swing.
        """
        parts = [f"{mode}"]
        if deadman is not None:
            parts.append("DEADMAN" if deadman else "released")
        parts.append(f"scale b{boom_scale:.2f} s{stick_scale:.2f} w{swing_scale:.2f}")
        parts.append(f"sent b{boom:+.2f} s{stick:+.2f} w{swing:+.2f}")
        tilt, f = self._get("tilt", now)
        parts.append("tilt " + (f or f"{math.degrees(tilt):+.2f}deg"))
        for name, label in (("front_margin", "Mf"), ("rear_margin", "-Mr")):
            v, f = self._get(name, now)
            parts.append(f"{label} " + (f or f"{v / 1e3:.0f}kNm"))
        v, f = self._get("monitor", now)
        parts.append("monitor " + (f or str(v)))
        v, f = self._get("time_to_tip", now)
        parts.append("tip in " + (f or ("none" if not math.isfinite(v) else f"{v:.1f}s")))
        g, f = self._get("guard", now)
        if f != "-":
            s, fs = self._get("guard_scaling", now)
            scale = "" if fs else f" x{s:.2f}"
            parts.append("guard " + (f or str(g)) + scale)
        return " | ".join(parts)


def in_place(line: str, width: int | None = None) -> str:
    """``line`` for a terminal: back to column 0, the line (cut to ``width``), erase to EOL."""
    if width is not None and width > 1 and len(line) > width - 1:
        line = line[:width - 1]
    return "\r" + line + "\x1b[K"


@dataclass(frozen=True)
class JoyConfig:
    """Joystick mapping (teleop_twist_joy's parameter names where they apply).

    ``enable_button``: the deadman button index; ``enable_turbo_button``: the turbo button
    (-1: none); ``axis_boom``, ``axis_stick``, ``axis_swing``: axis indices (a positive axis
    value raises the boom / moves the stick out / swings the boom to the left, times the
    scale); ``scale_boom``, ``scale_stick``, ``scale_swing``: command per unit axis;
    ``scale_turbo_boom``, ``scale_turbo_stick``, ``scale_turbo_swing``: the same with turbo
    held; ``deadzone``: |axis| below it counts as zero. The three axes must differ.
    """

    enable_button: int = 4
    enable_turbo_button: int = 5
    axis_boom: int = 1
    axis_stick: int = 4
    axis_swing: int = 0
    scale_boom: float = 0.5
    scale_stick: float = 0.5
    scale_swing: float = 0.5
    scale_turbo_boom: float = 1.0
    scale_turbo_stick: float = 1.0
    scale_turbo_swing: float = 1.0
    deadzone: float = 0.05

    def __post_init__(self) -> None:
        for name in ("enable_button", "axis_boom", "axis_stick", "axis_swing"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int) or v < 0:
                raise ValueError(f"teleop parameter {name}: must be an index >= 0, got {v!r}")
        v = self.enable_turbo_button
        if isinstance(v, bool) or not isinstance(v, int) or v < -1:
            raise ValueError(f"teleop parameter enable_turbo_button: must be an index >= 0 "
                             f"or -1 (none), got {v!r}")
        if v == self.enable_button:
            raise ValueError("teleop parameters enable_button, enable_turbo_button: must "
                             f"differ, both {v}")
        axes = {"axis_boom": self.axis_boom, "axis_stick": self.axis_stick,
                "axis_swing": self.axis_swing}
        for a, b in (("axis_boom", "axis_stick"), ("axis_boom", "axis_swing"),
                     ("axis_stick", "axis_swing")):
            if axes[a] == axes[b]:
                raise ValueError(f"teleop parameters {a}, {b}: must differ (one axis would "
                                 f"move two circuits), both {axes[a]}")
        for name in ("scale_boom", "scale_stick", "scale_swing", "scale_turbo_boom",
                     "scale_turbo_stick", "scale_turbo_swing"):
            s = getattr(self, name)
            if not (isinstance(s, (int, float)) and math.isfinite(s) and 0.0 < s <= 1.0):
                raise ValueError(f"teleop parameter {name}: must be in (0, 1], got {s!r}")
        if not (math.isfinite(self.deadzone) and 0.0 <= self.deadzone < 1.0):
            raise ValueError(f"teleop parameter deadzone: must be in [0, 1), got "
                             f"{self.deadzone!r}")


class JoyMapper:
    """Joy messages in, spool commands out; :meth:`tick` at the publish rate.

    ``timeout`` (s): with the deadman held but no Joy message for that long (the joystick
    unplugged, the driver dead), the command returns to zero as if it were released.
    """

    def __init__(self, config: JoyConfig, timeout: float = 0.3) -> None:
        self.config = config
        self.timeout = timeout
        self.enabled = False
        self._cmd = (0.0, 0.0, 0.0)
        self._last: float | None = None
        self._zero_pending = False

    def joy(self, axes: Sequence[float], buttons: Sequence[int], now: float) -> None:
        """Apply one Joy message received at ``now`` (s)."""
        c = self.config

        def button(i: int) -> bool:
            return 0 <= i < len(buttons) and bool(buttons[i])

        def axis(i: int) -> float:
            v = float(axes[i]) if 0 <= i < len(axes) else 0.0
            if not math.isfinite(v) or abs(v) < c.deadzone:
                return 0.0
            return max(-1.0, min(1.0, v))

        self._last = now
        if not button(c.enable_button):
            self._release()
            return
        turbo = c.enable_turbo_button >= 0 and button(c.enable_turbo_button)
        kb = c.scale_turbo_boom if turbo else c.scale_boom
        ks = c.scale_turbo_stick if turbo else c.scale_stick
        kw = c.scale_turbo_swing if turbo else c.scale_swing
        self.enabled = True
        self._cmd = (axis(c.axis_boom) * kb, axis(c.axis_stick) * ks, axis(c.axis_swing) * kw)

    def _release(self) -> None:
        if self.enabled:
            self._zero_pending = True
        self.enabled = False
        self._cmd = (0.0, 0.0, 0.0)

    def tick(self, now: float) -> tuple[float, float, float] | None:
        """(boom, stick, swing) to publish now, or None.

        None when idle: the deadman released and its one zero sent.
        """
        if self.enabled and self._last is not None and now - self._last > self.timeout:
            self._release()
        if self.enabled:
            return self._cmd
        if self._zero_pending:
            self._zero_pending = False
            return (0.0, 0.0, 0.0)
        return None
