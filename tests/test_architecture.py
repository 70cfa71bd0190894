"""The structure the code promises, read from its source with ``ast``.

* no import cycle anywhere in ``model/`` and ``app/`` (module-level imports, as Python runs
  them: ``from pkg import sub`` imports the module ``pkg.sub``, every import also runs its
  parent packages);
* imports at module level: at most three inside functions, each with its reason in a comment;
  importing by name (``importlib.import_module``, ``__import__``) only in the registry of
  ``emd-lab`` commands, ``app/cli/commands.py``, whose every handler exists and imports (the
  registry's lazy imports keep ``emd-lab --help`` light: tests/test_cli_startup.py);
* ``model/`` imports no GUI, plotting or distributed-engine library;
* no module over 450 lines, no function over 60, no class over 250 (the compiled loop excepted);
* the dashboard's imports run one way through its layers (``app/dashboard/__init__.py``):
  compute → state → figures, scene → panels → side tabs → spine, each subpackage importing only
  itself and lower layers; a side tab imports no other side tab; the rest of ``app/`` enters
  the dashboard by its server only.
"""

from __future__ import annotations

import ast
import importlib
import inspect
from collections.abc import Iterator
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
PACKAGES = ("model", "app")
MAX_LINES = 450
MAX_FUNCTION_IMPORTS = 3
REGISTRY = "app.cli.commands"
"""The one module that imports by name: each command's handler, when the command runs."""
UI_OR_ENGINE = ("viser", "plotly", "matplotlib", "dask", "distributed", "tqdm", "pymoo")


def _modules() -> dict[str, Path]:
    out = {}
    for package in PACKAGES:
        for path in sorted((REPO / package).rglob("*.py")):
            parts = path.relative_to(REPO).with_suffix("").parts
            name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
            out[name] = path
    return out


MODULES = _modules()


def _resolve(node: ast.Import | ast.ImportFrom, here: str) -> Iterator[str]:
    """Module names of ours an import statement runs (without their parents)."""
    if isinstance(node, ast.Import):
        for alias in node.names:
            yield alias.name
        return
    base = node.module or ""
    if node.level:  # relative import
        package = here if MODULES[here].name == "__init__.py" else here.rpartition(".")[0]
        for _ in range(node.level - 1):
            package = package.rpartition(".")[0]
        base = f"{package}.{base}" if base else package
    yield base
    for alias in node.names:
        if f"{base}.{alias.name}" in MODULES:
            yield f"{base}.{alias.name}"


def _with_parents(name: str) -> Iterator[str]:
    parts = name.split(".")
    for k in range(1, len(parts) + 1):
        yield ".".join(parts[:k])


def _function_imports(tree: ast.Module) -> Iterator[ast.Import | ast.ImportFrom]:
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            for inner in ast.walk(node):
                if isinstance(inner, (ast.Import, ast.ImportFrom)):
                    yield inner


def _graph() -> dict[str, set[str]]:
    graph: dict[str, set[str]] = {name: set() for name in MODULES}
    for name, path in MODULES.items():
        tree = ast.parse(path.read_text(), filename=str(path))
        nested = {id(n) for n in _function_imports(tree)}
        for node in ast.walk(tree):
            if isinstance(node, (ast.Import, ast.ImportFrom)) and id(node) not in nested:
                for target in _resolve(node, name):
                    graph[name] |= {m for m in _with_parents(target) if m in MODULES} - {name}
    return graph


def find_cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """One import cycle of ``graph`` (as a path that ends where it starts), or None."""
    state: dict[str, int] = {}  # 1: on the current path, 2: done
    path: list[str] = []

    def visit(node: str) -> list[str] | None:
        state[node] = 1
        path.append(node)
        for nxt in sorted(graph[node]):
            if state.get(nxt) == 1:
                return [*path[path.index(nxt) :], nxt]
            if nxt not in state and (found := visit(nxt)):
                return found
        path.pop()
        state[node] = 2
        return None

    for start in sorted(graph):
        if start not in state and (found := visit(start)):
            return found
    return None


def test_cycle_finder_finds_a_planted_cycle() -> None:
    assert find_cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": set()}) == ["a", "b", "c", "a"]
    assert find_cycle({"a": {"b"}, "b": set()}) is None


def test_the_graph_sees_the_known_edges() -> None:
    graph = _graph()
    assert "model.timedomain.simulate" in graph["model.scenario"]
    assert "app.cli.options.freq" in graph["app.cli.commands"]  # `from app.cli.options import freq`
    assert "app.dashboard.spine.session" in graph["app.dashboard.spine.server"]


def test_no_import_cycle_in_model_and_app() -> None:
    cycle = find_cycle(_graph())
    assert cycle is None, "import cycle: " + " → ".join(cycle or [])


def test_imports_inside_functions_are_few_and_say_why() -> None:
    found = []
    for name, path in MODULES.items():
        lines = path.read_text().splitlines()
        for node in _function_imports(ast.parse(path.read_text())):
            reason = "#" in lines[node.lineno - 1] or lines[node.lineno - 2].strip().startswith("#")
            found.append((name, node.lineno, reason))
    assert len(found) <= MAX_FUNCTION_IMPORTS, f"imports inside functions: {found}"
    assert all(reason for _, _, reason in found), (
        f"an import inside a function without a reason: {found}"
    )


@pytest.mark.parametrize("name", sorted(n for n in MODULES if n.startswith("model")))
def test_model_imports_no_gui_plotting_or_engine(name: str) -> None:
    tree = ast.parse(MODULES[name].read_text())
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            roots = [a.name.split(".")[0] for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module and not node.level:
            roots = [node.module.split(".")[0]]
        else:
            continue
        assert not set(roots) & set(UI_OR_ENGINE), f"{name} imports {roots}"


@pytest.mark.parametrize("name", sorted(MODULES))
def test_no_module_over_450_lines(name: str) -> None:
    n = len(MODULES[name].read_text().splitlines())
    assert n <= MAX_LINES, f"{name}: {n} lines"


def _imports_by_name(tree: ast.Module) -> Iterator[ast.Call]:
    """Calls that import a module named at run time: ``importlib.import_module(…)``,
    ``import_module(…)``, ``__import__(…)``."""
    for node in ast.walk(tree):
        if isinstance(node, ast.Call):
            func = node.func
            name = func.attr if isinstance(func, ast.Attribute) else getattr(func, "id", "")
            if name in ("import_module", "__import__"):
                yield node


def test_the_by_name_finder_finds_planted_imports() -> None:
    source = "import importlib\ndef f(m):\n    importlib.import_module(m)\n    __import__(m)\n"
    assert len(list(_imports_by_name(ast.parse(source)))) == 2
    assert not list(_imports_by_name(ast.parse("import importlib.metadata\n")))


def test_only_the_registry_imports_by_name() -> None:
    found = [
        (name, node.lineno)
        for name, path in MODULES.items()
        for node in _imports_by_name(ast.parse(path.read_text()))
        if name != REGISTRY
    ]
    assert not found, f"imports by name outside {REGISTRY} (add a command there instead): {found}"
    assert list(_imports_by_name(ast.parse(MODULES[REGISTRY].read_text())))


def _registry_handlers() -> list[tuple[str, str]]:
    registry = importlib.import_module(REGISTRY)
    return [(c.name, c.handler) for c in registry.COMMANDS]


@pytest.mark.parametrize(("command", "handler"), _registry_handlers())
def test_every_registry_handler_exists_and_imports(command: str, handler: str) -> None:
    module_name, sep, function = handler.partition(":")
    assert sep and module_name in MODULES, f"{command}: {handler!r} is not 'module:function'"
    run = getattr(importlib.import_module(module_name), function, None)
    assert callable(run), f"{command}: {module_name} has no function {function!r}"
    assert len(inspect.signature(run).parameters) == 1, f"{command}: {handler} takes (args)"
    assert importlib.import_module(REGISTRY).load_handler(command) is run


MAX_FUNCTION_LINES = 60
MAX_CLASS_LINES = 250
SIZE_EXCEPTIONS = frozenset({("model/timedomain/loop.py", "run")})
"""(module path, name) of the functions allowed to be longer: the compiled simulation loop."""


def oversized(source: str, path: str) -> list[str]:
    """Functions over :data:`MAX_FUNCTION_LINES` and classes over :data:`MAX_CLASS_LINES`
    lines in ``source`` (a function's lines without those of an excepted function inside it)."""
    tree = ast.parse(source)
    excepted = [
        node
        for node in ast.walk(tree)
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef))
        and (path, node.name) in SIZE_EXCEPTIONS
    ]
    found = []
    for node in ast.walk(tree):
        if not isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            continue
        if node in excepted:
            continue
        assert node.end_lineno is not None
        lines = node.end_lineno - node.lineno + 1
        for inner in excepted:
            assert inner.end_lineno is not None
            if node.lineno < inner.lineno and inner.end_lineno <= node.end_lineno:
                lines -= inner.end_lineno - inner.lineno + 1
        limit = MAX_CLASS_LINES if isinstance(node, ast.ClassDef) else MAX_FUNCTION_LINES
        if lines > limit:
            kind = "class" if isinstance(node, ast.ClassDef) else "function"
            found.append(f"{path}:{node.lineno} {kind} {node.name}: {lines} lines")
    return found


def test_size_check_finds_a_planted_long_function_and_class() -> None:
    body = "".join(f"    x{k} = {k}\n" for k in range(60))
    assert oversized(f"def f():\n{body}", "m.py") == ["m.py:1 function f: 61 lines"]
    assert oversized("def f():\n" + "".join(body.splitlines(True)[:59]), "m.py") == []
    methods = "".join(f"    def m{k}(self):\n        return {k}\n\n" for k in range(84))
    assert oversized(f"class C:\n{methods}", "m.py") == ["m.py:1 class C: 252 lines"]
    inner = body.replace("    x", "        x")
    loop = f"def _make():\n    def run():\n{inner}{inner}    return run\n"
    assert oversized(loop, "model/timedomain/loop.py") == [], "run is excepted, and not counted"
    assert oversized(loop, "other.py") != []


def test_no_function_over_60_lines_and_no_class_over_250_lines() -> None:
    found = []
    for path in MODULES.values():
        found += oversized(path.read_text(), str(path.relative_to(REPO)))
    assert not found, "too long:\n" + "\n".join(found)


DASHBOARD = "app.dashboard"
DASHBOARD_LAYERS: tuple[frozenset[str], ...] = (
    frozenset({"compute"}),
    frozenset({"state"}),
    frozenset({"figures", "scene"}),
    frozenset({"panels"}),
    frozenset({"sidetabs"}),
    frozenset({"spine"}),
)
"""The dashboard's subpackages, lowest first, as ``app/dashboard/__init__.py`` states them."""
SIDE_TABS = frozenset({"about", "explore", "paper", "strategies"})
"""The modules of ``app.dashboard.sidetabs`` that are tabs (the others serve them)."""
DASHBOARD_ENTRY = "app.dashboard.spine.server"
"""The one module of the dashboard that the rest of ``app/`` imports (``emd-lab serve``)."""


def _layer(module: str) -> int | None:
    """The layer of a module of the dashboard (None for the package itself or a stray module)."""
    parts = module.split(".")
    if len(parts) < 3 or parts[:2] != DASHBOARD.split("."):
        return None
    return next((k for k, names in enumerate(DASHBOARD_LAYERS) if parts[2] in names), None)


def layering_violations(graph: dict[str, set[str]]) -> list[str]:
    """The imports of ``graph`` that break the dashboard's layering: a subpackage imports only
    itself and lower layers; a side tab imports no other side tab; outside the dashboard only
    :data:`DASHBOARD_ENTRY` is imported; every module lives in a layered subpackage."""
    prefix = DASHBOARD + "."
    found = []
    for source, targets in sorted(graph.items()):
        mine = _layer(source)
        if source.startswith(prefix) and mine is None:
            found.append(f"{source}: not in a subpackage of {DASHBOARD_LAYERS}")
        for target in sorted(t for t in targets if t.startswith(prefix)):
            theirs = _layer(target)
            if mine is None:
                if not source.startswith(prefix) and not DASHBOARD_ENTRY.startswith(target):
                    found.append(f"{source} → {target}: enter the dashboard by {DASHBOARD_ENTRY}")
                continue
            same = source.split(".")[2] == target.split(".")[2]
            if theirs is not None and not same and theirs >= mine:
                found.append(f"{source} → {target}: imports its own or a higher layer")
            tabs = [m.split(".")[3] for m in (source, target) if m.count(".") == 3]
            if same and len(tabs) == 2 and set(tabs) <= SIDE_TABS and tabs[0] != tabs[1]:
                found.append(f"{source} → {target}: a side tab imports another")
    return found


def test_the_layering_check_finds_planted_violations() -> None:
    d = DASHBOARD
    fine = {f"{d}.figures.bode": {f"{d}.compute.pipeline", f"{d}.figures.plot_style"}}
    assert layering_violations(fine) == []
    planted = {
        f"{d}.figures.bode": {f"{d}.spine.session"},  # upwards
        f"{d}.scene.cars": {f"{d}.figures.bode"},  # sideways, the same layer
        f"{d}.sidetabs.explore": {f"{d}.sidetabs.strategies", f"{d}.sidetabs.engine_job"},
        f"{d}.flat": set(),  # a module outside the subpackages
        "app.cli.freq": {f"{d}.figures.bode"},  # entered elsewhere than the server
        "app.cli.serve": {d, f"{d}.spine", DASHBOARD_ENTRY},
    }
    found = layering_violations(planted)
    assert len(found) == 5, found
    assert not [f for f in found if "engine_job" in f or "app.cli.serve" in f]


def test_the_dashboard_imports_run_one_way_through_its_layers() -> None:
    graph = _graph()
    assert all(
        _layer(m) is not None for m in graph if m.startswith(DASHBOARD + ".") and m.count(".") > 2
    )
    assert {m.split(".")[2] for m in graph if _layer(m) is not None} == set().union(
        *DASHBOARD_LAYERS
    )
    found = layering_violations(graph)
    assert not found, "the dashboard's layering is broken:\n" + "\n".join(found)
