"""Keyboard teleoperation logic: key bindings, the deadman state machine, terminal input.

Everything here is free of ROS: the bindings and the :class:`Teleop` state machine are pure
(time is passed in), and :class:`KeyReader` only touches a file descriptor. The node
(``teleop/node.py``) glues them to the topics.

The layout follows ``teleop_twist_keyboard``: the 3 x 3 block around ``k`` moves the two arm
circuits, the keys either side of the block's middle row (``h`` and ``;``) swing the upper
structure, ``q/z`` scale all speeds, ``w/x`` the boom only, ``e/c`` the stick only, ``t/b``
the swing only::

    u  i  o        i / ,   boom up / down            (boom command +/-)
 h  j  k  l  ;     l / j   stick out / in            (stick command +/-)
    m  ,  .        h / ;   swing left / right        (swing command +/-)
                   u o m . the four diagonals        k or space: stop

    p  pick the payload (publish ``payload_mass``)   d  drop it (publish 0 kg)
    r  reset the simulator                           Ctrl-C or Ctrl-D: quit

Signs follow the hydraulics: a positive boom command raises the boom (``boom_angle``
increases), a positive stick command moves the stick out (``stick_angle`` increases towards
0), a positive swing command swings the boom to the left (the swing angle psi increases,
counter-clockwise seen from above; ``swing/valve_command``, for the 3D model). Commands are
spool commands in [-1, 1]: direction times the current scale. A key sets all three
directions at once (a terminal repeats only the last key held), so the swing keys stop the
arm and the arm keys stop the swing.

Deadman: a moving command holds only while its key keeps arriving. A terminal repeats a held
key every few tens of milliseconds; when no key arrives for ``key_timeout`` seconds (the key
was released, or input stopped) the command returns to zero and a single zero command is
sent, after which the teleop is idle and publishes nothing (so it does not fight a scenario
player). Time is passed in by the caller (seconds, any monotonic origin), so the machine is
tested without a clock.
"""

import math
import os
import select
import sys
import termios
import tty
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from enum import Enum
from typing import Any

#: key -> (boom direction, stick direction, swing direction)
MOVE_BINDINGS: Mapping[str, tuple[int, int, int]] = {
    "i": (1, 0, 0),
    ",": (-1, 0, 0),
    "l": (0, 1, 0),
    "j": (0, -1, 0),
    "u": (1, -1, 0),
    "o": (1, 1, 0),
    "m": (-1, -1, 0),
    ".": (-1, 1, 0),
    "h": (0, 0, 1),    # swing left (counter-clockwise seen from above)
    ";": (0, 0, -1),   # swing right
}

#: key -> (boom scale factor, stick scale factor, swing scale factor)
SCALE_BINDINGS: Mapping[str, tuple[float, float, float]] = {
    "q": (1.1, 1.1, 1.1),
    "z": (0.9, 0.9, 0.9),
    "w": (1.1, 1.0, 1.0),
    "x": (0.9, 1.0, 1.0),
    "e": (1.0, 1.1, 1.0),
    "c": (1.0, 0.9, 1.0),
    "t": (1.0, 1.0, 1.1),
    "b": (1.0, 1.0, 0.9),
}

STOP_KEYS = frozenset({"k", " "})
PICK_KEY = "p"
DROP_KEY = "d"
RESET_KEY = "r"
QUIT_KEYS = frozenset({"\x03", "\x04"})  # Ctrl-C, Ctrl-D

#: Smallest scale the speed keys go down to (a scale of 0 could never be raised again).
MIN_SCALE = 0.05
#: Largest scale: the spool command range is [-1, 1].
MAX_SCALE = 1.0

#: The key help printed by the node at start.
HELP = """\
Moving the boom, stick and swing (hold the key; release = stop):
    u  i  o        i / ,   boom up / down
 h  j  k  l  ;     l / j   stick out / in
    m  ,  .        h / ;   swing left / right
                   u o m . diagonals;  k or space: stop
q/z: all speeds +/-10 %   w/x: boom speed only   e/c: stick only   t/b: swing only
p: pick the payload   d: drop it   r: reset the simulator   Ctrl-C / Ctrl-D: quit
"""


class Event(Enum):
    """What a key asks for besides motion."""

    NONE = "none"
    PICK = "pick"
    DROP = "drop"
    RESET = "reset"
    QUIT = "quit"
    UNKNOWN = "unknown"


@dataclass(frozen=True)
class TeleopConfig:
    """Teleop parameters, validated once.

    ``key_timeout`` (s): deadman time without a key before the command returns to zero.
    ``boom_scale``, ``stick_scale``, ``swing_scale``: initial command magnitudes in
    [MIN_SCALE, MAX_SCALE].
    ``payload_mass`` (kg): the mass published by the pick key.
    """

    key_timeout: float = 0.3
    boom_scale: float = 0.5
    stick_scale: float = 0.5
    swing_scale: float = 0.5
    payload_mass: float = 5000.0

    def __post_init__(self) -> None:
        """Reject values that would make the teleop unsafe or meaningless."""
        if not (math.isfinite(self.key_timeout) and self.key_timeout > 0.0):
            raise ValueError(f"teleop parameter key_timeout: must be finite and > 0 s, "
                             f"got {self.key_timeout!r}")
        for name in ("boom_scale", "stick_scale", "swing_scale"):
            v = getattr(self, name)
            if not (math.isfinite(v) and MIN_SCALE <= v <= MAX_SCALE):
                raise ValueError(f"teleop parameter {name}: must be in [{MIN_SCALE}, "
                                 f"{MAX_SCALE}], got {v!r}")
        if not (math.isfinite(self.payload_mass) and self.payload_mass >= 0.0):
            raise ValueError(f"teleop parameter payload_mass: must be finite and >= 0 kg, "
                             f"got {self.payload_mass!r}")


@dataclass(frozen=True)
class Command:
    """Spool commands to publish, each in [-1, 1] (``swing`` 0 unless a swing key is held)."""

    boom: float
    stick: float
    swing: float = 0.0


@dataclass(frozen=True)
class KeyResult:
    """The outcome of one key: the event and, for pick/drop, the mass to publish (kg)."""

    key: str
    event: Event
    payload_mass: float | None = None


def classify(key: str) -> Event:
    """The event of a single key (motion, stop and scale keys give ``Event.NONE``)."""
    if key in QUIT_KEYS:
        return Event.QUIT
    if key == PICK_KEY:
        return Event.PICK
    if key == DROP_KEY:
        return Event.DROP
    if key == RESET_KEY:
        return Event.RESET
    if key in MOVE_BINDINGS or key in SCALE_BINDINGS or key in STOP_KEYS:
        return Event.NONE
    return Event.UNKNOWN


class Teleop:
    """Deadman state machine: keys in, spool commands out.

    Call :meth:`press` for every key with the time it arrived and :meth:`tick` at the publish
    rate; ``tick`` returns the command to publish now, or ``None`` when idle.
    """

    def __init__(self, config: TeleopConfig) -> None:
        """Start idle with zero commands and the configured scales."""
        self.config = config
        self.boom_scale = config.boom_scale
        self.stick_scale = config.stick_scale
        self.swing_scale = config.swing_scale
        self._direction = (0, 0, 0)
        self._last_key: float | None = None
        self._zero_pending = False

    @property
    def scales(self) -> tuple[float, float, float]:
        """(boom, stick, swing) command magnitudes now."""
        return (self.boom_scale, self.stick_scale, self.swing_scale)

    @property
    def active(self) -> bool:
        """True while a motion key holds a non-zero command."""
        return self._direction != (0, 0, 0)

    def command(self) -> Command:
        """The command the current direction and scales ask for (zero when idle)."""
        b, s, w = self._direction
        return Command(boom=b * self.boom_scale, stick=s * self.stick_scale,
                       swing=w * self.swing_scale)

    def press(self, key: str, now: float) -> KeyResult:
        """Apply one key that arrived at time ``now`` (s)."""
        event = classify(key)
        if key in MOVE_BINDINGS:
            self._direction = MOVE_BINDINGS[key]
            self._last_key = now
        elif key in STOP_KEYS or event is Event.QUIT:
            self._stop()
        elif key in SCALE_BINDINGS:
            fb, fs, fw = SCALE_BINDINGS[key]
            self.boom_scale = _clamp(self.boom_scale * fb, MIN_SCALE, MAX_SCALE)
            self.stick_scale = _clamp(self.stick_scale * fs, MIN_SCALE, MAX_SCALE)
            self.swing_scale = _clamp(self.swing_scale * fw, MIN_SCALE, MAX_SCALE)
            if self.active:  # a speed change while moving keeps the deadman alive
                self._last_key = now
        mass = None
        if event is Event.PICK:
            mass = self.config.payload_mass
        elif event is Event.DROP:
            mass = 0.0
        return KeyResult(key=key, event=event, payload_mass=mass)

    def press_all(self, keys: Iterable[str], now: float) -> list[KeyResult]:
        """Apply several keys that arrived together (e.g. one line of piped input)."""
        return [self.press(k, now) for k in keys]

    def input_ended(self) -> None:
        """Input stopped for good (EOF): return to zero at the next tick."""
        self._stop()

    def tick(self, now: float) -> Command | None:
        """The command to publish at time ``now`` (s), or ``None`` when there is nothing to send.

        While a motion key is fresh (last seen at most ``key_timeout`` ago) this is the
        motion command; once it goes stale the state returns to zero and one zero command is
        returned; after that ``None`` until the next motion key.
        """
        if self.active and self._last_key is not None and (
                now - self._last_key > self.config.key_timeout):
            self._stop()
        if self.active:
            return self.command()
        if self._zero_pending:
            self._zero_pending = False
            return Command(0.0, 0.0, 0.0)
        return None

    def _stop(self) -> None:
        if self.active:
            self._zero_pending = True
        self._direction = (0, 0, 0)
        self._last_key = None


def _clamp(x: float, low: float, high: float) -> float:
    return min(max(x, low), high)


def keys_from_text(text: str) -> list[str]:
    """Split raw input into keys: one key per character, line ends dropped (piped input)."""
    return [ch for ch in text if ch not in "\r\n"]


class KeyReader:
    """Keys from a file descriptor (stdin by default), as a context manager.

    On a terminal the descriptor is put in cbreak mode (keys arrive one by one, no echo,
    Ctrl-C still raises ``KeyboardInterrupt``) and the saved settings are restored on exit,
    whatever happens. Anything else (a pipe, a file) is read as it comes, line by line or in
    chunks, so the node can be driven by a pipe (``yes i | teleop_node``).
    """

    def __init__(self, fd: int | None = None) -> None:
        self.fd = sys.stdin.fileno() if fd is None else fd
        self._saved: list[Any] | None = None

    @property
    def is_tty(self) -> bool:
        """True when the descriptor is a terminal."""
        return os.isatty(self.fd)

    def __enter__(self) -> "KeyReader":
        if self.is_tty:
            self._saved = termios.tcgetattr(self.fd)
            tty.setcbreak(self.fd)
        return self

    def __exit__(self, *exc: object) -> None:
        if self._saved is not None:
            termios.tcsetattr(self.fd, termios.TCSADRAIN, self._saved)
            self._saved = None

    def read(self, timeout: float) -> str | None:
        """Wait up to ``timeout`` s for input: the text read, ``""`` if none, ``None`` at EOF."""
        ready, _, _ = select.select([self.fd], [], [], max(0.0, timeout))
        if not ready:
            return ""
        data = os.read(self.fd, 1024)
        if not data:
            return None
        return data.decode("utf-8", errors="replace")
