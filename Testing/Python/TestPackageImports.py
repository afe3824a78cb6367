# SPDX-License-Identifier: BSD-3-Clause
"""The Python package vdls imports one way round: the graph of its modules' imports of each
other (read from the sources with `ast`, imports inside functions included) has no cycle,
and no module of the package imports the command lines `vdls.render` and `vdls.view`. Every module of the
source folder is one that Python/CMakeLists.txt copies into the build.

    python3 TestPackageImports.py <source>/Python
"""

import ast
import os
import re
import sys

import vdls_testing as t

PYTHON_DIR = sys.argv[1]
PACKAGE_DIR = os.path.join(PYTHON_DIR, "vdls")
COMMAND_LINES = ("render", "view")  # what nothing in the package may import


def module_name(filename):
    return filename.split(".py")[0]    # __init__.py.in -> __init__


def imported(tree, modules):
    """The package modules that the parsed module imports (`import vdls.x`, `from vdls
    import x`, `from vdls.x import y`, `from . import x`, `from .x import y`; `import vdls`
    and `from vdls import <a name that is no module>` count as __init__)."""
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                parts = alias.name.split(".")
                if parts[0] == "vdls":
                    found.add(parts[1] if len(parts) > 1 and parts[1] in modules
                              else "__init__")
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level == 0 and not (base == "vdls" or base.startswith("vdls.")):
                continue
            parts = base.split(".")[1:] if node.level == 0 else [p for p in base.split(".") if p]
            if parts:
                found.add(parts[0] if parts[0] in modules else "__init__")
            else:
                for alias in node.names:
                    found.add(alias.name if alias.name in modules else "__init__")
    return found


files = sorted(f for f in os.listdir(PACKAGE_DIR) if f.endswith((".py", ".py.in")))
modules = {module_name(f): f for f in files}
graph = {}
for name, filename in modules.items():
    with open(os.path.join(PACKAGE_DIR, filename)) as f:
        # (A .py.in file holds CMake's @VARIABLES@: any value parses.)
        source = re.sub(r"@\w+@", "True", f.read())
        graph[name] = imported(ast.parse(source, filename), modules) - {name}
for name in sorted(graph):
    print("  %-12s -> %s" % (name, ", ".join(sorted(graph[name])) or "-"))
if len(graph) < 8 or not any(graph.values()):
    t.fail("read %d modules with %d imports: not the package" % (
        len(graph), sum(map(len, graph.values()))))

# A cycle: depth-first search, a module met again while it is still on the path.
cycles = []
state = {}


def visit(node, path):
    state[node] = "open"
    for nxt in sorted(graph[node]):
        if state.get(nxt) == "open":
            cycles.append(path[path.index(nxt):] + [nxt])
        elif nxt not in state:
            visit(nxt, path + [nxt])
    state[node] = "done"


for name in sorted(graph):
    if name not in state:
        visit(name, [name])
if cycles:
    t.fail("import cycles in vdls: " + "; ".join(" -> ".join(c) for c in cycles))

for cli in COMMAND_LINES:
    users = sorted(n for n, deps in graph.items() if cli in deps)
    if users:
        t.fail("vdls.%s is the command line only, but %s import%s it"
               % (cli, ", ".join(users), "s" * (len(users) == 1)))

with open(os.path.join(PYTHON_DIR, "CMakeLists.txt")) as f:
    listed = set(re.findall(r"^\s+(\w+\.py)\)?\s*$", f.read(), re.M))
missing = sorted(set(module_name(f) + ".py" for f in files) - listed)
if missing:
    t.fail("not in Python/CMakeLists.txt's vdls_python_files: " + ", ".join(missing))

print("TestPackageImports passed: %d modules, %d imports between them, no cycle, nothing "
      "imports %s" % (len(graph), sum(map(len, graph.values())),
                      ", ".join("vdls." + c for c in COMMAND_LINES)))
sys.exit(0)
