"""The package's modules: one home for every name, no cycle, no facade.

Read from the source (ast), over every module of ``loglo_ros/`` (subpackages included):

- a module-level function is defined in one file of its package only (the subcommand
  handlers ``run`` of ``cli/`` excepted: that is the interface each one provides);
- the modules import each other in a cycle-free order, at module level; the compiled
  integrator (``model/compiled/``) imports nothing of the phase machine (``model/hybrid/``),
  and the equations neither;
- no module is a facade (a body of imports and ``__all__`` only), and every name imported from
  a module of the package, anywhere in the package, its tests, benchmarks and tools, is imported
  from the module that defines it (the embedded runtime's top level, which loads rclpy's
  names lazily for :mod:`loglo_ros.ros`, is the one API that names things it does not define);
- a function-level import says its reason in a comment (it saves start-up time or keeps an
  optional dependency optional) and does not repeat a module-level one; in ``model/`` and
  ``capacity/`` it is one of the few listed below, and no model function imports a model
  module;
- the hybrid system's parts are where docs/architecture.md says they are.
"""

import ast
from pathlib import Path

import loglo_ros

PACKAGE = Path(loglo_ros.__file__).parent
ROOT = PACKAGE.parent
#: the packages these checks hold for: all of them
CHECKED = tuple(sorted(p.name for p in PACKAGE.iterdir() if (p / "__init__.py").is_file()))
#: the packages whose function-level imports are listed one by one (:data:`FUNCTION_LEVEL`)
LISTED = ("model", "capacity")
#: module-level functions each module of a package defines as its interface
INTERFACE = {"loglo_ros.cli": {"run"}}

#: the function-level imports there may be (module, what it imports): each saves start-up
#: time or keeps an optional dependency optional, and says so in a comment
FUNCTION_LEVEL = {
    ("loglo_ros.model.plots", "matplotlib"),
    ("loglo_ros.model.plots", "matplotlib.pyplot"),
    ("loglo_ros.model.runner", "tqdm"),
    ("loglo_ros.capacity.plot", "matplotlib"),
    ("loglo_ros.capacity.plot", "matplotlib.pyplot"),
    ("loglo_ros.capacity.sweep", "tqdm"),
    ("loglo_ros.capacity.sweep", "distributed"),
    ("loglo_ros.capacity.payload", "loglo_ros.model.hybrid.simulator"),
    ("loglo_ros.model.hybrid.integrators", "scipy.integrate"),
    ("loglo_ros.model.hybrid.guards", "scipy.optimize"),
    ("loglo_ros.model.hybrid.spatial", "scipy.integrate"),
    ("loglo_ros.model.spatial_runner", "matplotlib"),
    ("loglo_ros.model.spatial_runner", "matplotlib.pyplot"),
}


def _name(path):
    """The dotted module name of a file of the package (a package by its ``__init__``)."""
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _files(*packages):
    return sorted({*(p for pkg in packages for p in (PACKAGE / pkg).rglob("*.py")),
                   *PACKAGE.glob("*.py")})


#: every module of the checked packages: name -> (path, tree)
MODULES = {_name(p): (p, ast.parse(p.read_text(encoding="utf-8"))) for p in _files(*CHECKED)}
#: every module of the package
ALL = {_name(p) for p in PACKAGE.rglob("*.py")}


def _base(module, path, node):
    """The module an ``ImportFrom`` in ``module`` (file ``path``) imports from, dotted."""
    if node.level == 0:
        return node.module or ""
    parts = module.split(".")
    if path.name != "__init__.py":
        parts = parts[:-1]   # the package the module is in
    parts = parts[:len(parts) - (node.level - 1)]
    return ".".join(parts + ([node.module] if node.module else []))


def _imported(module, path, node):
    """(module, name or None) for each thing an import statement imports."""
    if isinstance(node, ast.Import):
        return [(a.name, None) for a in node.names]
    if not isinstance(node, ast.ImportFrom):
        return []
    base = _base(module, path, node)
    return [(f"{base}.{a.name}", None) if f"{base}.{a.name}" in ALL else (base, a.name)
            for a in node.names]


def _ours(module, path, node):
    """The checked modules an import statement imports (submodules as themselves)."""
    return {m for m, _ in _imported(module, path, node) if m in MODULES}


def _deps():
    return {mod: set().union(*[_ours(mod, path, n) for n in tree.body]) - {mod}
            for mod, (path, tree) in MODULES.items()}


def _defined(tree):
    """The names a module defines at module level (functions, classes, assignments)."""
    out = set()
    body = [*tree.body]
    for node in tree.body:  # and in a module-level if (TYPE_CHECKING, a fallback import)
        if isinstance(node, ast.If):
            body += [*node.body, *node.orelse]
    for node in body:
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef):
            out.add(node.name)
        elif isinstance(node, ast.Assign | ast.AnnAssign | ast.AugAssign):
            targets = node.targets if isinstance(node, ast.Assign) else [node.target]
            out |= {n.id for t in targets for n in ast.walk(t) if isinstance(n, ast.Name)}
    return out


def _package(mod, path):
    return mod if path.name == "__init__.py" else mod.rpartition(".")[0]


def test_no_function_is_defined_in_two_files():
    """Within each package: the model's subpackages, each node's room, the cli ..."""
    where = {}
    for mod, (path, tree) in MODULES.items():
        pkg = _package(mod, path)
        for node in tree.body:
            if isinstance(node, ast.FunctionDef) and node.name not in INTERFACE.get(pkg, ()):
                where.setdefault((pkg, node.name), set()).add(mod)
    twice = {f"{pkg}.{name}": sorted(mods) for (pkg, name), mods in where.items()
             if len(mods) > 1}
    assert twice == {}


def test_the_modules_import_each_other_without_a_cycle():
    deps = _deps()
    order = []
    left = dict(deps)
    while left:
        ready = sorted(m for m, d in left.items() if d <= set(order))
        assert ready, f"import cycle among {sorted(left)}"
        order += ready
        for m in ready:
            del left[m]
    at = {m: order.index(f"loglo_ros.model.{m}") for m in
          ("kernels", "modes", "compiled.model", "hybrid.integrators", "hybrid.segments",
           "hybrid.simulator", "runner")}
    assert at["kernels"] < at["modes"] < at["compiled.model"] < at["hybrid.integrators"] \
        < at["hybrid.segments"] < at["hybrid.simulator"] < at["runner"]


def test_the_layers_import_only_downwards():
    """The equations import neither the compiled integrator nor the phase machine, and the
    compiled integrator does not import the phase machine."""
    users = {"compiled": ("hybrid",),
             "": ("compiled", "hybrid")}   # model/*.py: the equations and their records
    top_users = {"predict", "runner", "plots", "warmup", "spatial_runner"}   # uses of the model
    wrong = []
    for mod, deps in _deps().items():
        if not mod.startswith("loglo_ros.model."):
            continue
        rest = mod[len("loglo_ros.model."):]
        layer = rest.split(".")[0] if "." in rest else ""
        if layer == "" and rest in top_users:
            continue
        for banned in users.get(layer, ()):
            wrong += [f"{mod} imports {d}" for d in deps
                      if d.startswith(f"loglo_ros.model.{banned}.")]
    assert wrong == []


def test_no_module_is_a_facade():
    """A module whose body is only imports (and ``__all__``) gives its names a second home."""
    facades = []
    for mod, (_, tree) in MODULES.items():
        body = [n for n in tree.body
                if not (isinstance(n, ast.Expr) and isinstance(n.value, ast.Constant))]
        imports = [n for n in body if isinstance(n, ast.Import | ast.ImportFrom)]
        others = [n for n in body if n not in imports and not (
            isinstance(n, ast.Assign) and [ast.unparse(t) for t in n.targets] == ["__all__"])]
        ours = [n for n in imports if any(m.startswith("loglo_ros.") for m, _ in
                                          _imported(mod, MODULES[mod][0], n))]
        if ours and not others:
            facades.append(mod)
    assert facades == []


def test_every_name_is_imported_from_its_home():
    """``from loglo_ros.model.x import name``: ``name`` is defined in ``x`` (or is a module),
    in the package, its tests, its benchmarks and its tools alike."""
    trees = {}
    for path in [*PACKAGE.rglob("*.py"), *(ROOT / "test").rglob("*.py"),
                 *(ROOT / "benchmarks").rglob("*.py"), *(ROOT / "tools").rglob("*.py")]:
        trees[path] = ast.parse(path.read_text(encoding="utf-8"))
    defined = {mod: _defined(tree) for mod, (_, tree) in MODULES.items()
               if mod != "loglo_ros.runtime"}
    away = []
    for path, tree in trees.items():
        mod = _name(path) if path.is_relative_to(PACKAGE) else path.stem
        for node in ast.walk(tree):
            for target, name in _imported(mod, path, node):
                if name is not None and target in defined and name not in defined[target]:
                    away.append(f"{path.relative_to(ROOT)}:{node.lineno}: {target}.{name}")
    assert away == []


def test_function_level_imports_are_the_listed_ones_each_with_its_reason():
    found, silent, again = set(), [], []
    for mod, (path, tree) in MODULES.items():
        lines = path.read_text(encoding="utf-8").splitlines()
        top = {m for n in tree.body for m, _ in _imported(mod, path, n)}
        for fn in ast.walk(tree):
            if not isinstance(fn, ast.FunctionDef | ast.AsyncFunctionDef):
                continue
            inner = [n for n in ast.walk(fn) if isinstance(n, ast.Import | ast.ImportFrom)]
            for node in inner:
                pairs = {(mod, m) for m, _ in _imported(mod, path, node)}
                if mod.split(".")[1] in LISTED:
                    found |= pairs
                again += [f"{mod}.{fn.name}: {m}" for _, m in pairs if m in top]
            if inner:
                first = min(n.lineno for n in inner)
                said = any("#" in lines[i] for i in range(max(fn.lineno, first - 3), first))
                if not said:
                    silent.append(f"{mod}.{fn.name}")
    assert found == FUNCTION_LEVEL
    assert silent == []
    assert again == []


def test_no_model_module_is_imported_inside_a_model_function():
    hidden = []
    for mod, (path, tree) in MODULES.items():
        if not mod.startswith("loglo_ros.model"):
            continue
        for fn in ast.walk(tree):
            if isinstance(fn, ast.FunctionDef | ast.AsyncFunctionDef):
                for node in ast.walk(fn):
                    if _ours(mod, path, node):
                        hidden.append(f"{mod}.{fn.name}: {ast.unparse(node)}")
    assert hidden == []


def test_the_hybrid_system_parts_live_in_their_modules():
    from loglo_ros.model import assessment, impact, modes, plant
    from loglo_ros.model.hybrid import integrators, records, segments, simulator, timeline

    assert modes.Phase.__module__ == "loglo_ros.model.modes"
    assert {k.value for k in modes.EventKind} == {"tip_onset", "impact", "overturn",
                                                  "both_lift", "trigger", "payload"}
    assert {k.value for k in modes.GuardKind} == {"tip", "touchdown", "overturn", "lift",
                                                  "trigger"}
    for fn in (modes.reset_tip_onset, modes.reset_impact, modes.mode_energy,
               modes.guard_tip_front, modes.guard_touchdown, modes.guard_overturn):
        assert fn.__module__ == "loglo_ros.model.modes"
    assert plant.ModelPlant.__module__ == "loglo_ros.model.plant"
    assert simulator.Simulator.__module__ == "loglo_ros.model.hybrid.simulator"
    assert records.SimState.__module__ == "loglo_ros.model.hybrid.records"
    assert timeline.InputTimeline.__module__ == "loglo_ros.model.hybrid.timeline"
    assert segments.PhaseMachine.__module__ == "loglo_ros.model.hybrid.segments"
    assert integrators.Tolerances.__module__ == "loglo_ros.model.hybrid.integrators"
    for impl in (integrators.CompiledIntegrator, integrators.ScipyIntegrator):
        assert issubclass(impl, integrators.SegmentIntegrator)
    assert assessment.assess.__module__ == "loglo_ros.model.assessment"
    assert impact.constrained_impact.__module__ == "loglo_ros.model.impact"


def test_a_kernel_called_from_python_runs_through_one_compiled_entry():
    """A model kernel has no Python wrapper of its own (jit.py): a call from Python goes to
    its one entry, and gives what the plain Python function gives (a clamped command
    polynomial, bit for bit)."""
    import numpy as np

    from loglo_ros.model import kernels as kn
    from loglo_ros.model.jit import direct, python_entry

    entry = python_entry(kn.command)
    assert python_entry(kn.command) is entry
    S = kn.pack_segment(kn.STABLE, 0.0, (0.2, 1.5, -0.3, 0.0, 0.0, 0.0),
                        (-0.9, -0.4, 0.0, 0.05, 0.0, 0.0), ())
    plain = getattr(kn.command, "py_func", kn.command)
    fast = direct(kn.command)
    seen = set()
    for t in np.linspace(-1.0, 3.0, 41):
        for o in (kn.S_BOOM, kn.S_STICK):
            want = plain(S, o, float(t))
            assert kn.command(S, o, float(t)) == want
            assert entry(S, o, float(t)) == want
            assert fast(S, o, float(t)) == want
            seen.add(want if abs(want) == 1.0 else 0.0)
    assert seen == {-1.0, 0.0, 1.0}   # clamped at both ends and inside


def test_no_test_module_imports_another_and_test_mirrors_the_package():
    """Shared test code lives in support modules (live_run, domains, launch_stubs,
    runtime_peers/), and test/ has a folder for each part of the package."""
    tests = sorted((ROOT / "test").rglob("test_*.py"))
    names = {p.stem for p in tests}
    crossing = []
    for path in tests:
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                mods = [node.module]
            elif isinstance(node, ast.Import):
                mods = [a.name for a in node.names]
            else:
                continue
            crossing += [f"{path.relative_to(ROOT)}: {m}" for m in mods
                         if m.split(".")[0] in names]
    assert crossing == []
    assert not list((ROOT / "test").glob("test_*.py")), "a test module at the top of test/"
    folders = {p.parent.relative_to(ROOT / "test").parts[0] for p in tests}
    parts = {p.name for p in PACKAGE.iterdir() if (p / "__init__.py").is_file()}
    assert parts - folders == set(), "a part of the package without its test folder"
