"""The shape of the package: the tests run the checkout, and no module imports a module that
imports it back (imports flow cli → stages → shared types)."""

import ast
from pathlib import Path

import networkx as nx

import nlgraph
from conftest import ROOT


def test_the_tests_import_the_checkout():
    assert Path(nlgraph.__file__).resolve().parent == ROOT / "nlgraph"


def _module(path: Path) -> str:
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def test_no_import_cycles():
    graph = nx.DiGraph()
    modules = {_module(p): p for p in (ROOT / "nlgraph").rglob("*.py")}
    for name, path in modules.items():
        graph.add_node(name)
        package = name if path.name == "__init__.py" else name.rpartition(".")[0]
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ImportFrom):
                base = node.module or ""
                if node.level:
                    base = ".".join(package.split(".")[: len(package.split(".")) - node.level + 1] + ([base] if base else []))
                targets = [base] + [f"{base}.{alias.name}" for alias in node.names]
            elif isinstance(node, ast.Import):
                targets = [alias.name for alias in node.names]
            else:
                continue
            for target in targets:
                if target in modules and target != name:
                    graph.add_edge(name, target)
    # a package's __init__ re-exporting its own submodule is not a cycle of the code's design
    for name in list(graph.nodes):
        for target in list(graph.successors(name)):
            if target.startswith(name + "."):
                graph.remove_edge(name, target)
    assert graph.has_edge("nlgraph.compiler", "nlgraph.ir.lower")  # the scan sees imports
    assert graph.has_edge("nlgraph.cli.check", "nlgraph.cli.common")
    cycles = list(nx.simple_cycles(graph))
    assert cycles == [], cycles


def test_no_module_defines_a_top_level_name_twice():
    """A second `_MOTIONS = …` further down a module silently changes what the code above it reads
    (twice a reading went wrong so: `_CLAUSE_ENDS`, `_MOTIONS`)."""
    twice = []
    for path in sorted((ROOT / "nlgraph").rglob("*.py")):
        seen: set[str] = set()
        for node in ast.parse(path.read_text(encoding="utf-8")).body:
            targets = node.targets if isinstance(node, ast.Assign) else [node.target] if isinstance(node, ast.AnnAssign) \
                else [node] if isinstance(node, (ast.FunctionDef, ast.ClassDef)) else []
            for target in targets:
                name = target.id if isinstance(target, ast.Name) else getattr(target, "name", None)
                if name is None:
                    continue
                if name in seen:
                    twice.append(f"{path.relative_to(ROOT)}: {name}")
                seen.add(name)
    assert twice == []
