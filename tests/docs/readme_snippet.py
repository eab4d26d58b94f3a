#!/usr/bin/env python3
"""docs.readme_snippet: every README code block marked `<!-- snippet: PATH -->` is PATH verbatim.

The README shows examples/embedding.cpp, which the install/consumer test compiles and runs against
an installed iapf::core; this test makes the README's copy that very file, byte for byte, so the
code a reader copies is code that builds. Usage: readme_snippet.py REPO_ROOT
"""
import pathlib
import re
import sys


def main() -> int:
    root = pathlib.Path(sys.argv[1])
    readme = (root / "README.md").read_text(encoding="utf-8")
    marks = list(re.finditer(r"<!-- snippet: (\S+) -->\n```[a-z]*\n(.*?)```\n", readme, re.S))
    if not marks:
        print("README.md has no <!-- snippet: PATH --> code block", file=sys.stderr)
        return 1
    failed = 0
    for m in marks:
        path, shown = m.group(1), m.group(2)
        source = root / path
        if not source.is_file():
            print(f"README.md: snippet names {path}, which does not exist", file=sys.stderr)
            failed += 1
            continue
        want = source.read_text(encoding="utf-8")
        if shown != want:
            line = readme.count("\n", 0, m.start()) + 1
            shown_lines, want_lines = shown.splitlines(), want.splitlines()
            first = next((k for k, (a, b) in enumerate(zip(shown_lines, want_lines)) if a != b),
                         min(len(shown_lines), len(want_lines)))
            print(f"README.md:{line}: the snippet differs from {path} at its line {first + 1}:\n"
                  f"  README: {shown_lines[first] if first < len(shown_lines) else '<end>'}\n"
                  f"  {path}: {want_lines[first] if first < len(want_lines) else '<end>'}",
                  file=sys.stderr)
            failed += 1
        else:
            print(f"README.md shows {path} verbatim ({want.count(chr(10))} lines)")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
