#!/usr/bin/env python3
"""Run every command shown in the docs and match its output, so the docs cannot drift.

In README.md and docs/*.md, a fenced block whose lines start with `$ ` is a console session:
each `$ command` is run with bash in a scratch directory that links designs/ and tests/ from
the source tree (so relative paths work and nothing is written into the tree), with the built
gyrochain first on PATH. The lines shown after a command must appear in its output, in order
(a shown subset is fine: "..." lines and a trailing "(abridged)" on the command are allowed).
A block preceded by `<!-- doc-test: skip REASON -->` is not run.

usage: doc_test.py SOURCE_DIR GYROCHAIN_BINARY"""
import os, re, subprocess, sys, tempfile

src, cli = sys.argv[1], os.path.abspath(sys.argv[2])
files = [os.path.join(src, "README.md")] + sorted(
    os.path.join(src, "docs", f) for f in os.listdir(os.path.join(src, "docs")) if f.endswith(".md"))


def sessions(path):
    lines = open(path, encoding="utf-8").read().split("\n")
    i, skip = 0, False
    while i < len(lines):
        line = lines[i]
        if line.strip().startswith("<!-- doc-test: skip"):
            skip = True
        if line.startswith("```"):
            j = i + 1
            while j < len(lines) and not lines[j].startswith("```"):
                j += 1
            block = lines[i + 1:j]
            if block and block[0].startswith("$ ") and not skip:
                yield i + 1, block
            skip = False
            i = j + 1
            continue
        if line.strip() and not line.strip().startswith("<!--"):
            skip = False
        i += 1


def commands(block):
    cmd, out = None, []
    for line in block:
        if line.startswith("$ "):
            if cmd is not None:
                yield cmd, out
            cmd, out = line[2:], []
        else:
            out.append(line)
    if cmd is not None:
        yield cmd, out


failures, count = [], 0
with tempfile.TemporaryDirectory() as work:
    for d in ("designs", "tests", "scripts"):
        os.symlink(os.path.join(src, d), os.path.join(work, d))
    bindir = os.path.join(work, "bin")
    os.mkdir(bindir)
    os.symlink(cli, os.path.join(bindir, "gyrochain"))
    env = dict(os.environ, PATH=bindir + os.pathsep + os.environ["PATH"])
    for path in files:
        rel = os.path.relpath(path, src)
        for lineno, block in sessions(path):
            for cmd, expected in commands(block):
                count += 1
                cmd = re.sub(r"\s+\(abridged\)\s*$", "", cmd)
                res = subprocess.run(["bash", "-c", cmd], cwd=work, env=env, capture_output=True, text=True,
                                     timeout=300)
                actual = (res.stdout + res.stderr).split("\n")
                k = 0
                for want in expected:
                    if want.strip() in ("", "...", "…"):
                        continue
                    while k < len(actual) and actual[k].rstrip() != want.rstrip():
                        k += 1
                    if k == len(actual):
                        failures.append(f"{rel}:{lineno}: `{cmd}`: line not in the output, in order:\n"
                                        f"    {want!r}\n  output was:\n    " + "\n    ".join(actual[:60]))
                        break
                    k += 1
print(f"{count} documented commands run, {len(failures)} mismatched")
for f in failures:
    print("FAIL " + f)
sys.exit(1 if failures or count == 0 else 0)
