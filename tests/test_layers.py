"""The package's layers: scene -> transforms -> shading -> meshes -> gpu -> ui -> cli.

Read from the source (every import, also those inside functions): no module imports one of a
later layer, directly or through the modules between (``lessons`` -> ``ui`` once did), and
the modules grouped by layer (``gpu``, ``ui``: one node each) import in no circle.
"""

from __future__ import annotations

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "pv112demo"
LAYERS = ("scene", "transforms", "shading", "meshes", "gpu", "ui", "cli")


def modules() -> dict[str, set[str]]:
    """Each module of the package ("ui.app") -> the package's modules it imports."""
    names = {}
    for path in PACKAGE.rglob("*.py"):
        parts = path.relative_to(PACKAGE).with_suffix("").parts
        names[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = path
    graph = {}
    for name, path in names.items():
        deps = set()
        for node in ast.walk(ast.parse(path.read_text("utf-8"))):
            found = []
            if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                found = [node.module, *(f"{node.module}.{a.name}" for a in node.names)]
            elif isinstance(node, ast.Import):
                found = [a.name for a in node.names]
            deps |= {f.removeprefix("pv112demo.") for f in found if f.startswith("pv112demo.")}
        graph[name] = {d for d in deps if d in names and d != name}
    return graph


def group(module: str) -> str:
    """The node a module is in: its layer's package (gpu, ui), else itself."""
    return module.split(".")[0]


def layer(module: str) -> int | None:
    """The layer of a module, None for one between the layers (explain, lessons, ...)."""
    top = group(module)
    return LAYERS.index(top) if top in LAYERS else None


def reachable(graph: dict[str, set[str]], start: str) -> set[str]:
    seen, todo = set(), [start]
    while todo:
        for d in graph[todo.pop()]:
            if d not in seen:
                seen.add(d)
                todo.append(d)
    return seen


def test_the_graph_is_read():
    graph = modules()
    assert {"scene", "ui.app", "ui.state", "gpu.views", "cli"} <= graph.keys()
    assert "ui.state" in graph["ui.app"] and "scene" in graph["transforms"]


def test_no_import_runs_back_up_the_layers():
    graph = modules()
    upward = []
    for module in graph:
        own = layer(module)
        if own is None:
            continue
        for d in sorted(reachable(graph, module)):
            if layer(d) is not None and layer(d) > own:
                upward.append(f"{module} -> ... -> {d}")
    assert not upward, upward


def test_no_import_circle_between_layers_and_modules():
    graph = modules()
    groups: dict[str, set[str]] = {}
    for module, deps in graph.items():
        groups.setdefault(group(module), set()).update(group(d) for d in deps)
    circles = sorted(g for g in groups if g in reachable({k: v - {k} for k, v in groups.items()},
                                                         g))
    assert not circles, circles



def _path(module: str) -> Path:
    path = PACKAGE.joinpath(*module.split("."))
    return path / "__init__.py" if path.is_dir() else path.with_suffix(".py")


def loaded_imports(module: str) -> list[str]:
    """What a module imports when it is loaded (the package's and others', dotted names).

    The imports at the module's top level (also in a top-level ``if`` or ``try``), not those
    in functions (run later) nor those for type checkers (``if TYPE_CHECKING``, never run).
    """
    found: list[str] = []
    todo = list(ast.parse(_path(module).read_text("utf-8")).body)
    while todo:
        node = todo.pop()
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            todo += node.orelse
        elif isinstance(node, (ast.If, ast.Try)):
            todo += [*node.body, *node.orelse, *getattr(node, "finalbody", [])]
            todo += [s for h in getattr(node, "handlers", []) for s in h.body]
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            found += [node.module, *(f"{node.module}.{a.name}" for a in node.names)]
        elif isinstance(node, ast.Import):
            found += [a.name for a in node.names]
    return found


def loaded_modules() -> dict[str, set[str]]:
    """Each module -> the package's modules it imports when it is loaded."""
    names = modules().keys()
    return {name: {f.removeprefix("pv112demo.") for f in loaded_imports(name)} & names - {name}
            for name in names}


def test_no_module_loads_one_that_loads_it_back():
    # Module by module (the window's ui.* too): a circle here is an import that works only
    # in one order. The state's parts (lab_state, lecture, compare_session) take the state
    # as an argument and name AppState for type checkers only.
    graph = loaded_modules()
    assert {"ui.lecture", "ui.compare_session", "ui.lab_state"} <= graph["ui.state"]
    circles = sorted(m for m in graph if m in reachable(graph, m))
    assert not circles, circles


#: What draws or opens a window: the state and its parts load none of it.
GUI = ("imgui_bundle", "moderngl", "moderngl_window", "glfw", "pv112demo.gpu", "pv112demo.ui.app")


def test_the_state_and_its_parts_load_no_gui():
    # The state object and the sub-objects and actions it is made of (history, probe,
    # frame facts, presentation, lab, lecture, comparison) are tested without a window and
    # loaded by the command line before one opens: they import no GUI or GL module.
    graph = loaded_modules()
    part = {"ui.state", *reachable(graph, "ui.state")}
    assert {"ui.lecture", "ui.compare_session", "ui.lab_state", "ui.history"} <= part
    gui = [f"{name}: {n}" for name in sorted(part) for n in loaded_imports(name)
           if n.startswith(GUI)]
    assert not gui, gui
