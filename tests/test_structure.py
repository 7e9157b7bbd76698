"""The package's structure: no import circle, no private API of its dependencies, small modules, listed scripts."""

from __future__ import annotations

import ast
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
PACKAGE = REPO / "sb3_bnaf"
#: The dependencies whose private names (a component starting with one underscore) the package must not use.
DEPENDENCIES = ("torch", "stable_baselines3", "rl_zoo3", "multiprocessing")
#: "No file of the package over about 400 lines" (issue #20), with the slack "about" gives.
MAX_MODULE_LINES = 440


def module_names() -> dict[str, Path]:
    """Every module of the package by its dotted name (a package by its __init__)."""
    modules = {}
    for path in PACKAGE.rglob("*.py"):
        parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        modules[".".join(parts)] = path
    return modules


def import_graph() -> dict[str, set[str]]:
    """Module -> the package's modules it imports anywhere (at the top or inside a function)."""
    modules = module_names()
    graph: dict[str, set[str]] = {name: set() for name in modules}
    for name, path in modules.items():
        package = name.split(".") if path.name == "__init__.py" else name.split(".")[:-1]
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                targets = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = node.module or ""
                if node.level:  # relative: from the package, one level up per extra dot
                    base = ".".join(package[: len(package) - node.level + 1] + ([node.module] if node.module else []))
                targets = [base, *(f"{base}.{alias.name}" for alias in node.names)]
            else:
                continue
            graph[name].update(target for target in targets if target in modules and target != name)
    return graph


def find_cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """One import circle (its modules, the first repeated at the end), or None."""
    state: dict[str, str] = {}
    path: list[str] = []

    def visit(module: str) -> list[str] | None:
        state[module] = "open"
        path.append(module)
        for imported in sorted(graph[module]):
            if state.get(imported) == "open":
                return [*path[path.index(imported) :], imported]
            if imported not in state and (cycle := visit(imported)):
                return cycle
        path.pop()
        state[module] = "done"
        return None

    for module in sorted(graph):
        if module not in state and (cycle := visit(module)):
            return cycle
    return None


def test_the_cycle_finder_finds_a_circle():
    assert find_cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": set()}) == ["a", "b", "c", "a"]
    assert find_cycle({"a": {"b"}, "b": set()}) is None


def test_no_import_circle_inside_the_package():
    graph = import_graph()
    assert "sb3_bnaf.problems.problem" in graph and "sb3_bnaf.naf.naf" in graph
    assert "sb3_bnaf.problems.problem" in graph["sb3_bnaf.problems.paper"]  # function-level imports count too
    cycle = find_cycle(graph)
    assert cycle is None, " -> ".join(cycle)


def _private(dotted: str) -> bool:
    return any(part.startswith("_") and not part.startswith("__") for part in dotted.split("."))


def _dotted_base(node: ast.Attribute) -> str:
    """``a.b`` of the attribute chain ``a.b.c`` (the part before the last attribute)."""
    return ast.unparse(node.value)


def private_dependency_uses(source: str) -> list[str]:
    """Private names of :data:`DEPENDENCIES` a module's source uses: imported, or read as attributes of an import."""
    tree = ast.parse(source)
    aliases: dict[str, str] = {}  # local name -> the dependency's dotted name it stands for
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.split(".")[0] in DEPENDENCIES:
                    aliases[(alias.asname or alias.name).split(".")[0]] = (
                        alias.name if alias.asname else alias.name.split(".")[0]
                    )
                    if _private(alias.name):
                        found.append(alias.name)
        elif isinstance(node, ast.ImportFrom) and not node.level and (node.module or "").split(".")[0] in DEPENDENCIES:
            for alias in node.names:
                dotted = f"{node.module}.{alias.name}"
                aliases[alias.asname or alias.name] = dotted
                if _private(dotted):
                    found.append(dotted)
    # An override calling the base class's method of the same name (``EvalCallback._on_step(self)`` in an
    # ``_on_step``) uses the protected interface subclasses are meant to extend, not a private API.
    overridden = {
        item.name
        for node in ast.walk(tree)
        if isinstance(node, ast.ClassDef)
        for item in node.body
        if isinstance(item, ast.FunctionDef)
    }
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute) and not (node.attr in overridden and not _private(_dotted_base(node))):
            chain = []
            value: ast.expr = node
            while isinstance(value, ast.Attribute):
                chain.append(value.attr)
                value = value.value
            if isinstance(value, ast.Name) and value.id in aliases:
                dotted = ".".join([aliases[value.id], *reversed(chain)])
                if _private(dotted):
                    found.append(dotted)
    return sorted(set(found))


def test_the_private_name_finder_finds_them() -> None:
    source = (
        "import torch as th\nfrom torch import nn\nimport rl_zoo3.exp_manager\nfrom stable_baselines3.common import utils\n"
        "th._fused_adam_(1)\nnn.ParameterList()._parameters\nrl_zoo3.exp_manager._x\nutils.polyak_update\n"
        "from torch._functorch import config\nimport numpy as np\nnp._private\nth.nn.Module.__call__\n"
        "class C(utils.Base):\n    def _step(self):\n        return utils.Base._step(self) + utils.Base._other(self)\n"
    )
    # ParameterList()._parameters is an attribute of a call's result, which a static scan cannot follow.
    assert private_dependency_uses(source) == [
        "rl_zoo3.exp_manager._x",
        "stable_baselines3.common.utils.Base._other",  # not an override of this class: private
        "torch._functorch.config",
        "torch._fused_adam_",
    ]


def test_the_package_uses_no_private_name_of_torch_sb3_the_zoo_or_multiprocessing() -> None:
    uses = {
        str(path.relative_to(REPO)): found
        for path in PACKAGE.rglob("*.py")
        if (found := private_dependency_uses(path.read_text()))
    }
    assert uses == {}


def test_no_module_outside_the_solver_imports_a_private_name_of_it() -> None:
    offenders = []
    for path in [*PACKAGE.rglob("*.py"), *(REPO / "benchmarks").rglob("*.py"), *(REPO / "tests").rglob("*.py")]:
        if path.is_relative_to(PACKAGE / "optimal"):
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("sb3_bnaf.optimal"):
                offenders += [f"{path.relative_to(REPO)}: {node.module}.{a.name}" for a in node.names if _private(a.name)]
                if _private(node.module):
                    offenders.append(f"{path.relative_to(REPO)}: {node.module}")
    assert offenders == []


def test_no_module_of_the_package_is_much_over_400_lines() -> None:
    long = {
        str(p.relative_to(REPO)): n for p in PACKAGE.rglob("*.py") if (n := len(p.read_text().splitlines())) > MAX_MODULE_LINES
    }
    assert long == {}


def test_benchmarks_readme_lists_every_script() -> None:
    for folder in (REPO / "benchmarks", REPO / "benchmarks" / "experiments"):
        readme = (folder / "README.md").read_text()
        missing = [p.name for p in folder.glob("*.py") if p.name not in readme]
        assert missing == [], f"{folder.relative_to(REPO)}/README.md does not name {missing}"
