"""Prints line N (1-based) of the first code block under the README's "Quick start"."""

import pathlib
import re
import sys

text = pathlib.Path(__file__).resolve().parents[1].joinpath("README.md").read_text()
section = re.search(r"^## Quick start\n(.*?)(?=^## )", text, re.S | re.M)
block = re.search(r"```[^\n]*\n(.*?)```", section.group(1), re.S) if section else None
if block is None:
    sys.exit("README.md has no code block under '## Quick start'")
lines = [line for line in block.group(1).splitlines() if line.strip()]
print(lines[int(sys.argv[1]) - 1])
