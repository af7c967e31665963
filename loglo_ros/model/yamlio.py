"""YAML loading with line numbers, and the small checks every file parser shares.

Parsers read a file once with :func:`load_yaml`, which returns the plain data and a
:class:`Source` that remembers the line of every key (dotted path, list items as ``[i]``).
Validation then calls the ``Source`` helpers, so every :class:`ConfigError` names the file,
the key, the line and the rule broken.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from ..errors import ConfigError


@dataclass
class Source:
    """Where data came from: the file name and the line of each dotted key."""

    file: str | None = None
    lines: dict[str, int] = field(default_factory=dict)

    def line(self, key: str) -> int | None:
        """Line (1-based) of ``key`` or of its closest parent that has one."""
        k = key
        while k:
            if k in self.lines:
                return self.lines[k]
            if "." not in k and "[" not in k:
                break
            cut = max(k.rfind("."), k.rfind("["))
            k = k[:cut]
        return None

    def error(self, key: str, rule: str) -> ConfigError:
        """Build (not raise) the error for ``key`` breaking ``rule``."""
        return ConfigError(rule, file=self.file, key=key or None, line=self.line(key))

    # -- shared checks -------------------------------------------------------------------
    def mapping(self, data: Any, key: str) -> Mapping[str, Any]:
        """``data`` must be a mapping."""
        if not isinstance(data, Mapping):
            raise self.error(key, f"must be a mapping, got {type(data).__name__}")
        return data

    def keys(self, data: Mapping[str, Any], key: str, *, required: Iterable[str] = (),
             optional: Iterable[str] = ()) -> None:
        """Reject unknown keys and report the first missing required key."""
        req = list(required)
        allowed = set(req) | set(optional)
        for k in data:
            if k not in allowed:
                name = str(k) if str(k).isprintable() else repr(str(k))  # one-line message
                raise self.error(join_key(key, name),
                                 f"unknown key (allowed: {', '.join(sorted(allowed))})")
        for k in req:
            if k not in data:
                raise self.error(join_key(key, k), "missing required key")

    def number(self, data: Mapping[str, Any], key: str, name: str, *,
               default: float | None = None, minimum: float | None = None,
               maximum: float | None = None, positive: bool = False) -> float:
        """A finite real number, optionally bounded; bool is not a number."""
        full = join_key(key, name)
        if name not in data:
            if default is None:
                raise self.error(full, "missing required key")
            return float(default)
        v = data[name]
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise self.error(full, f"must be a number, got {type(v).__name__} {v!r}")
        v = float(v)
        if not math.isfinite(v):
            raise self.error(full, f"must be finite, got {v}")
        if positive and v <= 0.0:
            raise self.error(full, f"must be > 0, got {v:g}")
        if minimum is not None and v < minimum:
            raise self.error(full, f"must be >= {minimum:g}, got {v:g}")
        if maximum is not None and v > maximum:
            raise self.error(full, f"must be <= {maximum:g}, got {v:g}")
        return v

    def vector(self, data: Mapping[str, Any], key: str, name: str, size: int) -> tuple[float, ...]:
        """A list of ``size`` finite numbers."""
        full = join_key(key, name)
        if name not in data:
            raise self.error(full, "missing required key")
        v = data[name]
        if not isinstance(v, (list, tuple)) or len(v) != size:
            raise self.error(full, f"must be a list of {size} numbers, got {v!r}")
        out = []
        for i, x in enumerate(v):
            if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x):
                raise self.error(f"{full}[{i}]", f"must be a finite number, got {x!r}")
            out.append(float(x))
        return tuple(out)

    def string(self, data: Mapping[str, Any], key: str, name: str, *,
               default: str | None = None, choices: Iterable[str] | None = None) -> str:
        """A string, optionally one of ``choices``."""
        full = join_key(key, name)
        if name not in data:
            if default is None:
                raise self.error(full, "missing required key")
            return default
        v = data[name]
        if not isinstance(v, str):
            raise self.error(full, f"must be a string, got {type(v).__name__} {v!r}")
        if choices is not None:
            allowed = list(choices)
            if v not in allowed:
                raise self.error(full, f"must be one of {', '.join(allowed)}, got {v!r}")
        return v


def join_key(key: str, name: str) -> str:
    """The dotted key ``key.name`` (``name`` alone at the top level), as errors name keys."""
    return f"{key}.{name}" if key else name


def _record_lines(node: yaml.Node, prefix: str, lines: dict[str, int], file: str | None) -> None:
    """Record the line of every key; a key given twice in one mapping is an error."""
    if isinstance(node, yaml.MappingNode):
        seen: dict[str, int] = {}
        for knode, vnode in node.value:
            name = str(knode.value)
            k = join_key(prefix, name)
            line = knode.start_mark.line + 1
            if name in seen:
                raise ConfigError(f"duplicate key (first given on line {seen[name]})",
                                  file=file, key=k, line=line)
            seen[name] = line
            lines[k] = line
            _record_lines(vnode, k, lines, file)
    elif isinstance(node, yaml.SequenceNode):
        for i, item in enumerate(node.value):
            k = f"{prefix}[{i}]"
            lines[k] = item.start_mark.line + 1
            _record_lines(item, k, lines, file)


#: libyaml's safe loader where PyYAML was built with it (the same documents, ~8x faster on
#: the corpus' scenario files), else the pure-Python one
_LOADER: Any = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def loads_yaml(text: str, *, file: str | None = None) -> tuple[Any, Source]:
    """Parse YAML text; a syntax error becomes a :class:`ConfigError` with its line."""
    src = Source(file=file)
    loader = _LOADER(text)
    try:
        # one parse: the node tree gives the lines, the same tree the data
        node = loader.get_single_node()
        data = loader.construct_document(node) if node is not None else None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        line = mark.line + 1 if mark is not None else None
        problem = getattr(exc, "problem", None) or str(exc)
        raise ConfigError(f"invalid YAML: {problem}", file=file, line=line) from exc
    except RecursionError as exc:
        raise ConfigError("invalid YAML: nested too deeply", file=file) from exc
    finally:
        loader.dispose()
    if node is not None:
        try:
            _record_lines(node, "", src.lines, file)
        except RecursionError as exc:
            raise ConfigError("invalid YAML: nested too deeply", file=file) from exc
    return data, src


def load_yaml(path: str | Path) -> tuple[Any, Source]:
    """Read and parse a YAML file; a missing file is a :class:`ConfigError` too."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as exc:
        raise ConfigError(f"cannot read file: {exc.strerror or exc}", file=str(p)) from exc
    except UnicodeDecodeError as exc:
        line = p.read_bytes()[: exc.start].count(b"\n") + 1
        raise ConfigError(f"not UTF-8 text (byte 0x{exc.object[exc.start]:02x} at offset "
                          f"{exc.start})", file=str(p), line=line) from exc
    return loads_yaml(text, file=str(p))
