"""The benches' import rule, checked by `bench_methods.py --smoke` (so the test suite keeps it): the scripts in
tools/ import the library, never each other; the library imports no script, and its modules import each other
without a cycle. Read from the sources (ast), so a broken rule is reported rather than half-imported."""
import ast
import os


def _imports(path):
    """Dotted names a file imports anywhere in it; `from benchlib import x` and `from . import x` also give
    benchlib.x, so submodules imported by name count."""
    with open(path) as f:
        tree = ast.parse(f.read(), path)
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            yield from (a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = ("benchlib" + ("." + node.module if node.module else "")) if node.level else node.module
            yield base
            if base == "benchlib":
                yield from ("benchlib." + a.name for a in node.names)


def import_problems(tools_dir):
    """A message per broken rule (none when the layout holds)."""
    scripts = {f[:-3] for f in os.listdir(tools_dir) if f.endswith(".py")}
    lib_dir = os.path.join(tools_dir, "benchlib")
    modules = {f[:-3] for f in os.listdir(lib_dir) if f.endswith(".py")}
    problems, graph = [], {}
    for name in sorted(scripts):
        for imp in _imports(os.path.join(tools_dir, name + ".py")):
            if imp.split(".")[0] in scripts - {name}:
                problems.append(f"tools/{name}.py imports the script {imp}")
    for name in sorted(modules):
        graph[name] = set()
        for imp in _imports(os.path.join(lib_dir, name + ".py")):
            if imp.split(".")[0] in scripts:
                problems.append(f"benchlib/{name}.py imports the script {imp}")
            elif imp.startswith("benchlib.") and imp.split(".")[1] in modules:
                graph[name].add(imp.split(".")[1])
    # Depth-first search; a module met again while on the current path closes a cycle.
    state = {}

    def visit(m, path):
        state[m] = "open"
        for n in sorted(graph[m]):
            if state.get(n) == "open":
                problems.append("benchlib import cycle: " + " -> ".join(path[path.index(n):] + [n]))
            elif n not in state:
                visit(n, path + [n])
        state[m] = "done"

    for m in sorted(graph):
        if m not in state:
            visit(m, [m])
    return list(dict.fromkeys(problems))
