#!/usr/bin/env python3
"""python.reproduce: tools/reproduce.py, writing into the build tree (not docs/), with tiny
ensembles (1 seed, 2 missions) produces a report with the six claim sections, a verdict for each,
ensemble tables with intervals, the ranking section, a Discussion section, and every figure it
links; it replaces only the figures it writes (a foreign PNG in figures/ survives, a stale one of
its own is removed) and leaves the git tree as it found it (`git status` of docs/, tools/,
scenarios/ and tests/python/ unchanged).

    test_reproduce.py IAPF_SIM OUT_DIR
"""
import csv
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
    figs = os.path.join(docs, "figures")
    os.makedirs(figs)
    # A figure of another page (docs/performance.md's performance_scaling.png is one) and a stale
    # figure of this tool's own.
    foreign, stale = os.path.join(figs, "performance_scaling.png"), os.path.join(
        figs, "diamond_A9_fig4_trajectories.png")
    for path in (foreign, stale):
        with open(path, "wb") as fh:
            fh.write(b"not a real png")
    git = shutil.which("git")

    # The folders the tool reads from or writes to by default (docs/ above all: it used to
    # delete docs/figures/performance_scaling.png); the rest of the tree may be edited while the
    # test runs.
    def status():
        if not git:
            return None
        q = subprocess.run([git, "-C", ROOT, "status", "--porcelain", "--untracked-files=all",
                            "--", "docs", "tools", "scenarios", "tests/python"],
                           capture_output=True, text=True)
        return set(q.stdout.splitlines()) if q.returncode == 0 else None
    before = status()
    runs = os.path.join(out, "runs")
    p = subprocess.run([sys.executable, os.path.join(ROOT, "tools", "reproduce.py"), "--sim", sim,
                        "--docs", docs, "--runs", runs, "--seeds", "1", "--missions", "2"],
                       capture_output=True, text=True)
    print(p.stdout)
    if not c.check(p.returncode == 0, f"reproduce exit {p.returncode}: {p.stderr[-500:]}"):
        return c.report()
    after = status()
    if before is not None:
        c.check(after == before, f"git status of docs/, tools/, scenarios/ unchanged: new "
                f"{sorted(after - before)}, gone {sorted(before - after)}")
    c.check(os.path.isfile(foreign), "a foreign PNG in figures/ survives")
    if os.path.isfile(foreign):
        with open(foreign, "rb") as fh:
            c.check(fh.read() == b"not a real png", "and is not rewritten")
    c.check(not os.path.exists(stale), "a stale PNG of its own is removed")
    with open(os.path.join(runs, "ensemble.csv")) as fh:
        rows = list(csv.DictReader(fh))
    keys = {(r["scenario"], r["algorithm"], r["dt"]) for r in rows if r["status"] == "ok"}
    c.check(len(keys) == 5 * 5 * 3, f"ensemble: 5 scenarios x 5 algorithms x 3 dt, got {len(keys)}")
    c.check(all(r["status"] == "ok" for r in rows), "every ensemble run ok")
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
    c.check(re.search(r"^## The paper's ranking", text, re.M) is not None, "ranking section")
    c.check(re.search(r"\d+/\d+ = \d+ % \[\d+, \d+\]", text) is not None,
            "shares with Wilson intervals")
    c.check("tools/ensemble.py" in text and "stop.when_all_arrived: false" in text,
            "states how the ensembles are made")
    links = re.findall(r"\]\(figures/([^)]+\.png)\)", text)
    c.check(len(set(links)) >= 20, f"{len(set(links))} figures linked")
    for name in sorted(set(links)):
        c.check(os.path.isfile(os.path.join(docs, "figures", name)), f"figures/{name} exists")
    on_disk = set(os.listdir(os.path.join(docs, "figures"))) - {os.path.basename(foreign)}
    c.check(on_disk == set(links), f"every figure written is linked: {sorted(on_disk - set(links))}")
    c.check(not re.search(r"\b20\d\d-\d\d-\d\d\b", text), "no date in the report")
    c.check(ROOT not in text and out not in text, "no absolute paths in the report")
    return c.report()


if __name__ == "__main__":
    sys.exit(main())
