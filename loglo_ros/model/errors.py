"""Domain exceptions of the model core, in one place."""

from __future__ import annotations


class LogloError(Exception):
    """Base of every error raised on purpose by loglo_ros."""


class ConfigError(LogloError, ValueError):
    """A machine, scenario or parameter file breaks a rule.

    The message names the file, the key (dotted path), the line where the YAML parser
    gives one, and the rule broken, e.g.
    ``msg_config/machines/cat215b.yaml:12: links.boom.mass: must be > 0, got -5``.
    """

    def __init__(self, rule: str, *, file: str | None = None, key: str | None = None,
                 line: int | None = None) -> None:
        self.rule = rule
        self.file = file
        self.key = key
        self.line = line
        where = ""
        if file:
            where = f"{file}:{line}: " if line is not None else f"{file}: "
        what = f"{key}: " if key else ""
        super().__init__(f"{where}{what}{rule}")


class ModelValidityError(LogloError):
    """The state has left what the model describes (both edges airborne, overturn)."""


class IntegrationError(LogloError):
    """The integrator failed (step size underflow, non-finite state)."""
