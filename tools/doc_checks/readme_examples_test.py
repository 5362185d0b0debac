#!/usr/bin/env python3
"""The README's examples hold: each `$ zenith-kin ...` example prints what the README shows
("..." stands for any text), every program it runs from build/release/ is a target of that
folder's CMakeLists.txt, every repository path it names exists, and the case counts of README.md
and test_cases/README.md (and the latter's table) match the test_cases/ folder.

Usage: readme_examples_test.py SOURCE_DIR ZENITH_KIN"""
import pathlib
import re
import subprocess
import sys

src = pathlib.Path(sys.argv[1])
kin = sys.argv[2]
failures = []


def fail(message):
    failures.append(message)


def code_blocks(text):
    return re.findall(r"^```[^\n]*\n(.*?)^```", text, re.S | re.M)


readme = (src / "README.md").read_text()
blocks = code_blocks(readme)

# 1. `$ build/release/tools/zenith-kin ARGS` then its output line.
examples = 0
for block in blocks:
    lines = block.splitlines()
    for i, line in enumerate(lines):
        m = re.match(r"\$ build/release/tools/zenith-kin (.*)", line)
        if not m or i + 1 >= len(lines):
            continue
        examples += 1
        args = m.group(1).split()
        shown = lines[i + 1]
        run = subprocess.run([kin, *args], cwd=src, capture_output=True, text=True)
        if run.returncode != 0:
            fail(f"zenith-kin {m.group(1)}: exit {run.returncode}: {run.stderr.strip()}")
            continue
        pattern = ".*".join(re.escape(part) for part in shown.split("..."))
        if not re.fullmatch(pattern, run.stdout.strip()):
            fail(f"zenith-kin {m.group(1)}: README shows {shown}, it prints {run.stdout.strip()}")
if examples < 4:
    fail(f"only {examples} zenith-kin examples found in README.md")

# 2. Programs run from build/release/DIR/NAME are targets of DIR/CMakeLists.txt.
def targets(cmake):
    text = cmake.read_text() if cmake.exists() else ""
    names = set(re.findall(r"(?:add_executable|zenith_add_benchmark)\(\s*([\w.-]+)[\s)]", text))
    for var, items in re.findall(r"foreach\((\w+) ([^)]*)\)", text):
        for prefix in re.findall(rf"add_executable\(([\w.-]*)\$\{{{var}\}}", text):
            names |= {prefix + item for item in items.split()}
    return names


for path in sorted(set(re.findall(r"build/release/([\w/.-]+)", readme))):
    folder, _, name = path.rpartition("/")
    if name not in targets(src / folder / "CMakeLists.txt"):
        fail(f"README runs build/release/{path}: no target {name} in {folder}/CMakeLists.txt")

# 3. Repository paths the README names exist (outputs after --out and globs aside).
roots = "bench|can_frames|controller|plant|tools|docs|test_cases"
for m in re.finditer(rf"(?<![\w/.-])((?:{roots})/[\w./-]*)", readme):
    path = m.group(1).rstrip(".")
    before = readme[max(0, m.start() - 6):m.start()]
    if "*" in readme[m.end():m.end() + 1] or before.endswith("--out "):
        continue
    if not (src / path).exists():
        fail(f"README names {path}, which does not exist")
for tool in sorted(set(re.findall(r"(?<![\w/])tools/([\w-]+)(?![\w/.-])", readme))):
    if not (src / "tools" / tool).is_file():
        fail(f"README names tools/{tool}, which is no script")

# 4. The catalogue's counts.
cases = sorted((src / "test_cases").glob("*.yaml"))
realtime = [c.stem for c in cases if re.search(r"^time:\s*realtime\b", c.read_text(), re.M)]
virtual = sorted(c.stem for c in cases if c.stem not in realtime)
m = re.search(r"the catalogue: (\d+) cases \((\d+) of them in real time\)", readme)
if not m:
    fail("README.md: no 'the catalogue: N cases (M of them in real time)'")
elif (int(m.group(1)), int(m.group(2))) != (len(cases), len(realtime)):
    fail(f"README.md says {m.group(1)} cases, {m.group(2)} in real time; "
         f"test_cases/ holds {len(cases)}, {len(realtime)} in real time")

cases_readme = (src / "test_cases" / "README.md").read_text()
draws = {}
for c in cases:
    d = re.search(r"^monte_carlo:\s*\{\s*draws:\s*(\d+)", c.read_text(), re.M)
    if d:
        draws[c.stem] = int(d.group(1))
held = (len(cases), len(virtual), len(virtual) - len(draws), len(draws),
        *sorted(set(draws.values())), len(realtime))
m = re.search(r"The catalogue holds (\d+) cases: (\d+) in virtual time \((\d+) plain cases and (\d+)"
              r"\s+Monte Carlo cases of (\d+)\s+draws each\) and (\d+) in real time", cases_readme)
if not m:
    fail("test_cases/README.md: no 'The catalogue holds N cases: V in virtual time (P plain cases "
         "and M Monte Carlo cases of D draws each) and R in real time'")
elif tuple(map(int, m.groups())) != held:
    fail(f"test_cases/README.md says {m.groups()}; the folder holds {held}")
table = sorted(set(re.findall(r"^\| ([a-z0-9-]+) \| (?:pass|xfail|fail) \|", cases_readme, re.M)))
if table != virtual:
    fail(f"test_cases/README.md's table: missing {sorted(set(virtual) - set(table))}, "
         f"not in test_cases/ {sorted(set(table) - set(virtual))}")

for f in failures:
    print("FAIL:", f)
print(f"{examples} zenith-kin examples, {len(cases)} cases checked; {len(failures)} failures")
sys.exit(1 if failures else 0)
