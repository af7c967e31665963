#!/usr/bin/env python3
"""docs/architecture.md's picture of who imports whom, read from the package's imports (ast).

Every ``import`` / ``from ... import`` of a ``loglo_ros`` module inside ``loglo_ros/`` is an
edge between the parts that hold the two modules (:data:`PARTS`: the model's layers, the
runtime, the seam, each node's room, ...); an import at module level draws a solid arrow,
one only inside functions (imported when first used) a dashed one. Imports under
``if TYPE_CHECKING:`` are types only and are left out, and so are ``loglo_ros.errors`` and
``loglo_ros.paths``, which nearly every part imports (the table in the doc says so).

``--write`` rewrites the mermaid block after ``<!-- import-graph -->`` in
docs/architecture.md; ``--check`` exits 1 when it differs (``test/package/test_tools.py`` runs it);
``--modules`` prints the module-level edges behind each arrow. A repository tool: it is not
installed.
"""

from __future__ import annotations

import argparse
import ast
import sys
from collections.abc import Iterator, Sequence
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PACKAGE = ROOT / "loglo_ros"
DOC = ROOT / "docs" / "architecture.md"
MARKER = "<!-- import-graph -->"

#: The parts of the picture: (id, label, module prefixes), the first matching prefix wins
#: (a prefix matches the module itself and the modules below it).
PARTS: tuple[tuple[str, str, tuple[str, ...]], ...] = (
    ("cli", "cli.py, __main__", ("loglo_ros.cli", "loglo_ros.__main__")),
    ("demo", "demo/", ("loglo_ros.demo",)),
    ("scoring", "scoring/", ("loglo_ros.scoring",)),
    ("capacity", "capacity/", ("loglo_ros.capacity",)),
    ("sim", "nodes/sim", ("loglo_ros.nodes.sim",)),
    ("monitor", "nodes/monitor", ("loglo_ros.nodes.monitor",)),
    ("guard", "nodes/guard", ("loglo_ros.nodes.guard",)),
    ("player", "nodes/player", ("loglo_ros.nodes.player",)),
    ("teleop", "nodes/teleop", ("loglo_ros.nodes.teleop",)),
    ("foxglove", "nodes/foxglove", ("loglo_ros.nodes.foxglove",)),
    ("common", "nodes/common", ("loglo_ros.nodes.common",)),
    ("catalog", "nodes/catalog.py", ("loglo_ros.nodes.catalog",)),
    ("nodes", "nodes/__init__ (rooms)", ("loglo_ros.nodes",)),
    ("ros", "ros.py (the seam)", ("loglo_ros.ros",)),
    ("runtime", "runtime/", ("loglo_ros.runtime",)),
    ("uses", "model: runner, predict, warmup, plots",
     ("loglo_ros.model.runner", "loglo_ros.model.predict", "loglo_ros.model.warmup",
      "loglo_ros.model.plots")),
    ("hybrid", "model/hybrid", ("loglo_ros.model.hybrid",)),
    ("compiled", "model/compiled", ("loglo_ros.model.compiled",)),
    ("model", "model: equations and files", ("loglo_ros.model",)),
)
#: imported by nearly everything: not drawn
LEFT_OUT = ("loglo_ros.errors", "loglo_ros.paths", "loglo_ros")


def _name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def part_of(module: str) -> str | None:
    """The id of the part holding ``module`` (None for the left-out ones)."""
    if module in LEFT_OUT:
        return None
    for pid, _, prefixes in PARTS:
        if any(module == p or module.startswith(p + ".") for p in prefixes):
            return pid
    raise ValueError(f"{module}: in no part of tools/import_graph.py's PARTS")


def _type_checking_nodes(tree: ast.Module) -> set[int]:
    out: set[int] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            out |= {id(n) for stmt in node.body for n in ast.walk(stmt)}
    return out


def imports(module: str, path: Path, modules: set[str]) -> Iterator[tuple[str, bool]]:
    """``(imported loglo_ros module, at module level)`` for each import in ``path``."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    skip = _type_checking_nodes(tree)
    functions = [f for f in ast.walk(tree) if isinstance(f, ast.FunctionDef | ast.AsyncFunctionDef)]
    inner = {id(n) for fn in functions for n in ast.walk(fn)}
    package = module.split(".") if path.name == "__init__.py" else module.split(".")[:-1]
    for node in ast.walk(tree):
        if id(node) in skip:
            continue
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[:len(package) - (node.level - 1)]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            targets = [f"{target}.{a.name}" if f"{target}.{a.name}" in modules else target
                       for a in node.names]
        else:
            continue
        for t in targets:
            if not t.startswith("loglo_ros"):
                continue
            while t not in modules and "." in t:
                t = t.rsplit(".", 1)[0]
            if t != module:
                yield t, id(node) not in inner


def module_edges() -> dict[tuple[str, str], bool]:
    """``(importer, imported) -> at module level`` (True if any import of it is)."""
    files = sorted(PACKAGE.rglob("*.py"))
    modules = {_name(p) for p in files}
    edges: dict[tuple[str, str], bool] = {}
    for path in files:
        mod = _name(path)
        for target, top in imports(mod, path, modules):
            edges[(mod, target)] = edges.get((mod, target), False) or top
    return edges


def part_edges() -> dict[tuple[str, str], bool]:
    """The arrows between parts: ``(from, to) -> solid`` (a module-level import)."""
    out: dict[tuple[str, str], bool] = {}
    for (a, b), top in module_edges().items():
        pa, pb = part_of(a), part_of(b)
        if pa is None or pb is None or pa == pb:
            continue
        out[(pa, pb)] = out.get((pa, pb), False) or top
    return out


def mermaid() -> str:
    """The mermaid flowchart of :func:`part_edges`, parts in the order of :data:`PARTS`."""
    order = {pid: i for i, (pid, _, _) in enumerate(PARTS)}
    lines = ["```mermaid", "flowchart TD"]
    lines += [f'    {pid}["{label}"]' for pid, label, _ in PARTS]
    for (a, b), solid in sorted(part_edges().items(), key=lambda e: (order[e[0][0]],
                                                                     order[e[0][1]])):
        lines.append(f"    {a} {'-->' if solid else '-.->'} {b}")
    lines.append("```")
    return "\n".join(lines) + "\n"


def doc_with_graph(text: str) -> str:
    """``text`` with the code block after :data:`MARKER` replaced by :func:`mermaid`."""
    if MARKER not in text:
        raise ValueError(f"{DOC.name}: no {MARKER} line (add it where the picture goes)")
    head, rest = text.split(MARKER, 1)
    body = rest.lstrip("\n")
    if body.startswith("```"):
        end = body.index("```\n", 3) + 4
        body = body[end:]
    return f"{head}{MARKER}\n{mermaid()}{body}"


def main(argv: Sequence[str] | None = None) -> int:
    """``--write``: rewrite the picture; ``--check``: status 1 if stale; ``--modules``: list."""
    ap = argparse.ArgumentParser(prog="tools/import_graph.py",
                                 description=__doc__.splitlines()[0])
    ap.add_argument("--write", action="store_true", help="rewrite docs/architecture.md's graph")
    ap.add_argument("--check", action="store_true", help="exit 1 if the graph is stale")
    ap.add_argument("--modules", action="store_true", help="print the module-level edges")
    ns = ap.parse_args(argv)
    if ns.modules:
        for (a, b), top in sorted(module_edges().items()):
            print(f"{a} -> {b}{'' if top else '  (in a function)'}")
        return 0
    if not (ns.write or ns.check):
        sys.stdout.write(mermaid())
        return 0
    text = DOC.read_text(encoding="utf-8")
    new = doc_with_graph(text)
    if ns.write:
        if new != text:
            DOC.write_text(new, encoding="utf-8")
            print(f"wrote {DOC}")
        return 0
    if ns.check:
        if new != text:
            print(f"{DOC}: the import graph differs (python tools/import_graph.py --write)")
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
