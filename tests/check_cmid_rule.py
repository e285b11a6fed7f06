#!/usr/bin/env python3
"""`cmid_pin` is read only by the part reader (issue 25): the part file's flag becomes the part's
pins there, and every other reader asks the core what it means (below). A use of the name
cmid_pin outside a string literal or comment in any other file of src/ or include/ (C++ or the
page's JavaScript) fails, naming the file and line. The files allowed, each for its reason:
  src/part_reader.cpp, src/part_pins.cpp, src/part_reader.hpp   the part reader and its pin table
  src/part_core.cpp                                             the part reader's core: the default core for the pins
  include/gyrochain/design.hpp                                  Part's member, which the reader sets
A string literal "cmid_pin" is the file's key (the reader's message, the writer's key, info's
JSON name) and is not a read.

Nor does any other file ask for the pin itself: has_pin("CMID") (in code, comments aside) appears
only in the part reader's files above and the chain builder (src/chain.cpp). Every other reader
asks the question it means, which the core table answers: Part::external_mid_capacitor() or
Chain::external_mid_capacitor() (the support component that sets f_mid, or none: the part's
internal pole, docs/theory.md Eq. 1.12).

usage: check_cmid_rule.py [ROOT]   (ROOT: the project directory, default .)
"""
import pathlib
import re
import sys

root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".")
allowed = {"src/part_reader.cpp", "src/part_pins.cpp", "src/part_reader.hpp", "src/part_core.cpp",
           "include/gyrochain/design.hpp"}
# Comments and string literals, removed before the search: // and /* */ comments, "..." and '...'
# and JavaScript's `...` (escapes kept inside them).
strip = re.compile(r'//[^\n]*|/\*.*?\*/|"(?:\\.|[^"\\\n])*"|\'(?:\\.|[^\'\\\n])*\'|`(?:\\.|[^`\\])*`', re.S)
name = re.compile(r"\bcmid_pin\b")
pin_allowed = {"src/part_reader.cpp", "src/part_pins.cpp", "src/part_reader.hpp", "src/part_core.cpp", "src/chain.cpp"}
comments = re.compile(r'//[^\n]*|/\*.*?\*/', re.S)
pin_question = re.compile(r'\bhas_pin\s*\(\s*"CMID"\s*\)')
files = sorted(p for d in ("src", "include") for p in (root / d).rglob("*")
               if p.suffix in (".cpp", ".hpp", ".h", ".js"))
if not files:
    sys.exit(f"check_cmid_rule: no sources under {root / 'src'}")
fail = []
for path in files:
    rel = path.relative_to(root).as_posix()
    text = path.read_text(encoding="utf-8")
    if rel not in pin_allowed:
        # Comments blanked, newlines kept for the line numbers.
        bare = comments.sub(lambda m: re.sub(r"[^\n]", " ", m.group(0)), text)
        for n, line in enumerate(bare.splitlines(), 1):
            if pin_question.search(line):
                fail.append(f"{rel}:{n}: has_pin(\"CMID\") outside the part reader and the chain builder: "
                            "ask what the code means, Part::external_mid_capacitor() (or the Chain's)")
    if rel in allowed:
        continue
    # Blank out comments and literals, keeping the newlines so the line numbers stay.
    code = strip.sub(lambda m: re.sub(r"[^\n]", " ", m.group(0)), text)
    for n, line in enumerate(code.splitlines(), 1):
        if name.search(line):
            fail.append(f"{rel}:{n}: cmid_pin read outside the part reader: ask Part::external_mid_capacitor() "
                        "(or the Chain's, or has_pin for another pin); the page asks the module (partPins)")
for f in fail:
    print(f)
sys.exit(1 if fail else 0)
