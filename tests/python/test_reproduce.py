#!/usr/bin/env python3
"""python.reproduce: tools/reproduce.py, writing into the build tree (not docs/), produces a
report with the six claim sections, a verdict for each, a Discussion section, and every figure
it links.

    test_reproduce.py IAPF_SIM OUT_DIR
"""
import os
import re
import shutil
import subprocess
import sys

from venv_python import ROOT, Checks, need_matplotlib

VERDICTS = ("reproduced", "partly reproduced", "refuted", "not testable")


def main():
    need_matplotlib()
    sim, out = sys.argv[1], sys.argv[2]
    c = Checks("test_reproduce")
    shutil.rmtree(out, ignore_errors=True)
    docs = os.path.join(out, "docs")
    p = subprocess.run([sys.executable, os.path.join(ROOT, "tools", "reproduce.py"), "--sim", sim,
                        "--docs", docs, "--runs", os.path.join(out, "runs")],
                       capture_output=True, text=True)
    print(p.stdout)
    if not c.check(p.returncode == 0, f"reproduce exit {p.returncode}: {p.stderr[-500:]}"):
        return c.report()
    with open(os.path.join(docs, "reproduction.md")) as fh:
        text = fh.read()
    c.check("generated" in text.splitlines()[0] and "tools/reproduce.py" in text,
            "header says generated, names the command")
    c.check("scripts/setup-python.sh" in text, "header names scripts/setup-python.sh")
    for n in range(1, 7):
        c.check(re.search(rf"^## Claim {n}:", text, re.M) is not None, f"section Claim {n}")
    found = re.findall(r"\*\*Verdict: ([a-z ]+)[.*]", text)
    c.check(len(found) == 6 and all(v in VERDICTS for v in found), f"6 verdicts: {found}")
    c.check(re.search(r"^## Discussion$", text, re.M) is not None, "## Discussion section")
    links = re.findall(r"\]\(figures/([^)]+\.png)\)", text)
    c.check(len(set(links)) >= 20, f"{len(set(links))} figures linked")
    for name in sorted(set(links)):
        c.check(os.path.isfile(os.path.join(docs, "figures", name)), f"figures/{name} exists")
    on_disk = set(os.listdir(os.path.join(docs, "figures")))
    c.check(on_disk == set(links), f"every figure written is linked: {sorted(on_disk - set(links))}")
    c.check(not re.search(r"\b20\d\d-\d\d-\d\d\b", text), "no date in the report")
    c.check(ROOT not in text and out not in text, "no absolute paths in the report")
    return c.report()


if __name__ == "__main__":
    sys.exit(main())
