#!/usr/bin/env python3
"""Checks the include structure of src/lsma (docs/architecture.md, "Layers").

Fails (exit 1, one line per finding) when
  - a folder includes from a folder it may not (the `forbidden` table below: the element
    stays behind the mapping, so the solvers never see which element the springs came from);
  - a folder of the core library includes the studies (verify/, a target of its own);
  - the includes between folders form a cycle (folder A includes B and B, perhaps through
    others, includes A);
  - the includes between files form a cycle.

Usage: scripts/check_layering.py [src/lsma]
"""
import re
import sys
from pathlib import Path

# Folders that must not include from the listed folders. fem/ (the elements) is known only
# to mapping/ (which turns elements into springs), run/ (which builds the problem) and the
# studies; io/ reads decks and knows only core/.
FORBIDDEN = {
    "lattice": {"fem"},
    "forces": {"fem"},
    "dynamics": {"fem"},
    "statics": {"fem"},
    "fracture": {"fem"},
    "bc": {"fem"},
}
# Folders that may include only the listed folders.
ONLY = {
    "io": {"io", "core"},  # the deck reader knows no solver, no mesh, no element
}

INCLUDE = re.compile(r'^\s*#\s*include\s+"lsma/([^"]+)"')


def includes_of(path: Path):
    for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
        m = INCLUDE.match(line)
        if m:
            yield number, m.group(1)


def find_cycle(graph):
    """Returns one cycle of the directed graph as a list of nodes, or None."""
    colour = {}
    stack = []

    def visit(node):
        colour[node] = 1
        stack.append(node)
        for nxt in sorted(graph.get(node, ())):
            if colour.get(nxt, 0) == 1:
                return stack[stack.index(nxt):] + [nxt]
            if colour.get(nxt, 0) == 0:
                found = visit(nxt)
                if found:
                    return found
        stack.pop()
        colour[node] = 2
        return None

    for node in sorted(graph):
        if colour.get(node, 0) == 0:
            found = visit(node)
            if found:
                return found
    return None


def main():
    root = Path(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).resolve().parent.parent / "src" / "lsma")
    if not root.is_dir():
        print(f"check_layering: {root}: no such folder")
        return 2
    problems = []
    files = {}
    folders = {}
    for path in sorted(root.rglob("*")):
        if path.suffix not in (".hpp", ".cpp", ".in") or not path.is_file():
            continue
        rel = path.relative_to(root).as_posix()
        folder = rel.split("/")[0]
        files.setdefault(rel, set())
        for number, target in includes_of(path):
            target_folder = target.split("/")[0]
            files[rel].add(target)
            if target_folder != folder:
                folders.setdefault(folder, set()).add(target_folder)
            if target_folder == "verify" and folder != "verify":
                problems.append(f"{root.name}/{rel}:{number}: the core library may not include the studies ({target})")
            if target_folder in FORBIDDEN.get(folder, ()):
                problems.append(f"{root.name}/{rel}:{number}: {folder}/ may not include {target_folder}/ ({target})")
            if folder in ONLY and target_folder not in ONLY[folder]:
                allowed = ", ".join(sorted(ONLY[folder]))
                problems.append(f"{root.name}/{rel}:{number}: {folder}/ may include only {allowed} ({target})")
    folder_cycle = find_cycle(folders)
    if folder_cycle:
        problems.append("folder include cycle: " + " -> ".join(f + "/" for f in folder_cycle))
    # File graph: a .cpp is a leaf (nobody includes it); cycles live among headers.
    header_graph = {f: {t for t in targets if t in files} for f, targets in files.items()}
    file_cycle = find_cycle(header_graph)
    if file_cycle:
        problems.append("file include cycle: " + " -> ".join(file_cycle))
    for p in problems:
        print(p)
    if problems:
        print(f"check_layering: {len(problems)} problem(s) in {root}")
        return 1
    print(f"check_layering: {len(files)} files, {len(folders)} folders with outside includes: no forbidden include, no cycle")
    return 0


if __name__ == "__main__":
    sys.exit(main())
