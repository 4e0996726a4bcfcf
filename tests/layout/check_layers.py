#!/usr/bin/env python3
"""The house rules a reader relies on: includes point one way (apps -> results ->
orchestrator -> engine; inside the orchestrator config -> graph -> studies -> store ->
execution -> commands -> mpi, each part including only those before it), no source file is
longer than 650 lines, and no document or source names a work round, an issue number or a
folder of the machine that made it. Prints every breach and exits 1 if there is one."""
import pathlib
import re
import sys

root = pathlib.Path(sys.argv[1])
layers = ["engine", "orchestrator", "results", "apps"]
parts = ["config", "graph", "studies", "store", "execution", "commands", "mpi"]
include = re.compile(r'#include "sweep/(engine|orchestrator|results)/(?:([a-z_]+)/)?')
breaches = []

def layer_of(path):
    return path.relative_to(root).parts[0]

def part_of(path):
    rel = path.relative_to(root / "orchestrator").parts
    return rel[3] if rel[0] == "include" else rel[1]

for layer in layers:
    for path in sorted((root / layer).rglob("*")):
        if path.suffix not in (".cpp", ".hpp"):
            continue
        text = path.read_text()
        lines = text.count("\n")
        if lines > 650:
            breaches.append(f"{path.relative_to(root)}: {lines} lines (at most 650)")
        for target, part in include.findall(text):
            if layers.index(target) > layers.index(layer):
                breaches.append(f"{path.relative_to(root)}: includes {target}/, a layer above")
            if layer == "orchestrator" and target == "orchestrator":
                own = part_of(path)
                if own in parts and part in parts and parts.index(part) > parts.index(own):
                    breaches.append(
                        f"{path.relative_to(root)}: part {own}/ includes {part}/, a part after it")
# The repository speaks of the tool: no work rounds, issue numbers or folders of the machine
# that made a file, in the docs, the study files, the reference results and the sources.
wording = re.compile(r"\b(?:session|round) [0-9]|\bissue [0-9#]|/root/|/home/|/work/|/tmp/[a-z]",
                     re.IGNORECASE)
documents = [root / "README.md", root / "ARCHITECTURE.md"]
for folder in ["docs", "studies", "results", *layers]:
    documents += [p for p in (root / folder).rglob("*")
                  if p.suffix in (".md", ".json", ".sql", ".cpp", ".hpp", ".txt", ".gp")]
for path in documents:
    for number, line in enumerate(path.read_text(errors="replace").splitlines(), 1):
        if wording.search(line):
            breaches.append(f"{path.relative_to(root)}:{number}: {line.strip()[:100]}")

for breach in breaches:
    print(breach)
print(f"{len(breaches)} breaches of the include order, the file size and the wording")
sys.exit(1 if breaches else 0)
