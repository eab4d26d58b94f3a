#!/usr/bin/env python3
"""python.replay: tools/replay.py's HTML of the diamond, looked at in headless Chromium.

    test_replay.py IAPF_SIM OUT_DIR

Runs scenarios/diamond.yaml, writes its replay (--max-frames 100, so that frames are decimated)
and opens it in Debian's chromium, offline (every host name resolves to nothing), from a file://
URL at two slider positions (#t=5 and #t=60). Each screenshot must show the 3D view drawn:
enough non-background pixels in the scene, each UAV's colour (trails, markers), the static
obstacles' slate and the moving obstacle's indigo; the two screenshots must differ, and the
moving obstacle must have moved between them. The DOM after #t=60 must say that the frame
nearest 60 s is shown. The same checks must reject the screenshots of an empty HTML page and of
two truncated copies of the replay (cut in plotly.js, cut in the figure's data): a blank page
fails them. Also: the HTML loads nothing from the network (no src/href to http(s) outside the
inline scripts), stays under 8 MB (and under 12 MB for tests/python/replay_swarm25.yaml, 25 UAVs
for 300 s), and a run written with --pairs none gets its links from --scenario.

The browser comes from scripts/install-browser.sh (apt-get install chromium, idempotent); the
test exits 77 (skip) when it cannot be installed, or when .venv/ lacks plotly or matplotlib.
Screenshots are kept in OUT_DIR for a person to look at.
"""
import importlib.util
import os
import re
import shutil
import subprocess
import sys
import tempfile

from venv_python import ROOT, SKIP_CODE, Checks, need_matplotlib

REPLAY = os.path.join(ROOT, "tools", "replay.py")
SCENARIO = os.path.join(ROOT, "scenarios", "diamond.yaml")
INSTALL_BROWSER = os.path.join(ROOT, "scripts", "install-browser.sh")
WINDOW = (1400, 1000)
MAX_BYTES = 8_000_000
SWARM = os.path.join(ROOT, "tests", "python", "replay_swarm25.yaml")
MAX_SWARM_BYTES = 12_000_000

# tools/replay.py's colours (UAVs 1-4, static obstacles, moving obstacles)
UAV_RGB = [(0x1f, 0x77, 0xb4), (0xff, 0x7f, 0x0e), (0x2c, 0xa0, 0x2c), (0xd6, 0x27, 0x28)]
STATIC_HUE, STATIC_SAT = (205.0, 232.0), (0.12, 0.5)     # "#7a8aa6", shaded and translucent
MOVING_HUE, MOVING_SAT = (240.0, 262.0), (0.3, 1.0)      # "#5940c0"
# The 3D scene's part of the screenshot (layout: x 0.1-0.67, y 0.26-0.97 of the page); rows
# as fractions of the screenshot, which may be taller than the page (new headless mode).
SCENE_COLS, SCENE_ROWS = (0.09, 0.68), (0.03, 0.62)
MIN_FOREGROUND = 0.03      # of the scene's pixels
MIN_UAV_PIXELS = 25        # per UAV colour
MIN_STATIC_PIXELS = 1500
MIN_MOVING_PIXELS = 100
MIN_CHANGED = 0.002        # of the screenshot's pixels between the two slider positions
MIN_MOVING_SHIFT = 5.0     # px of the moving obstacle's centroid between them


def chromium_flags(profile):
    return ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
            "--disable-background-networking", "--disable-component-update", "--disable-sync",
            f"--user-data-dir={profile}", "--enable-unsafe-swiftshader", "--hide-scrollbars",
            "--host-resolver-rules=MAP * ~NOTFOUND",   # offline: no host name resolves
            f"--window-size={WINDOW[0]},{WINDOW[1]}", "--virtual-time-budget=15000"]


def run_browser(browser, args, url):
    profile = tempfile.mkdtemp(prefix="iapf-chromium-")
    try:
        return subprocess.run([browser, *chromium_flags(profile), *args, url],
                              capture_output=True, text=True, timeout=180)
    finally:
        shutil.rmtree(profile, ignore_errors=True)


def screenshot(browser, html, fragment, png):
    if os.path.exists(png):
        os.remove(png)
    url = "file://" + os.path.abspath(html) + fragment
    p = run_browser(browser, [f"--screenshot={png}"], url)
    return p.returncode == 0 and os.path.isfile(png), p


def hsv(rgb):
    import numpy as np

    mx, mn = rgb.max(axis=-1), rgb.min(axis=-1)
    d = mx - mn
    r, g, b = rgb[..., 0], rgb[..., 1], rgb[..., 2]
    safe = np.where(d > 0, d, 1.0)
    h = np.where(mx == r, (g - b) / safe % 6, np.where(mx == g, (b - r) / safe + 2,
                                                       (r - g) / safe + 4)) * 60.0
    s = np.where(mx > 0, d / np.where(mx > 0, mx, 1.0), 0.0)
    return np.where(d > 0, h, -1.0), s, mx / 255.0


def look(png):
    """What a person would see in the scene: pixel counts by colour, and where the moving
    obstacle is. None if the file is not a readable image."""
    import numpy as np
    from matplotlib import image

    try:
        img = image.imread(png)
    except Exception:  # noqa: BLE001
        return None
    rgb = np.round(img[..., :3] * 255.0)
    H, W = rgb.shape[:2]
    r0, r1 = int(SCENE_ROWS[0] * H), int(SCENE_ROWS[1] * H)
    c0, c1 = int(SCENE_COLS[0] * W), int(SCENE_COLS[1] * W)
    scene = rgb[r0:r1, c0:c1]
    spread = scene.max(axis=-1) - scene.min(axis=-1)
    background = (spread < 12) & (scene.min(axis=-1) > 200)   # white, the light grey planes
    h, s, v = hsv(scene)
    info = {"rgb": rgb, "foreground": float(np.mean(~background))}
    info["uav"] = [int(np.sum(np.linalg.norm(scene - np.array(c), axis=-1) < 40)) for c in UAV_RGB]
    static = ((h >= STATIC_HUE[0]) & (h <= STATIC_HUE[1]) & (s >= STATIC_SAT[0])
              & (s <= STATIC_SAT[1]) & (v > 0.3) & (v < 0.97))
    moving = ((h >= MOVING_HUE[0]) & (h <= MOVING_HUE[1]) & (s >= MOVING_SAT[0]) & (v > 0.25))
    info["static"], info["moving"] = int(static.sum()), int(moving.sum())
    ys, xs = np.nonzero(moving)
    info["moving_at"] = (float(xs.mean()), float(ys.mean())) if len(xs) else None
    return info


def problems(info):
    """Why a screenshot does not show the replay ([] if it does)."""
    if info is None:
        return ["not a readable PNG"]
    out = []
    if info["foreground"] < MIN_FOREGROUND:
        out.append(f"3D view blank: {info['foreground']:.4f} of the scene is not background "
                   f"(< {MIN_FOREGROUND})")
    for n, count in enumerate(info["uav"], 1):
        if count < MIN_UAV_PIXELS:
            out.append(f"UAV {n}'s colour: {count} pixels < {MIN_UAV_PIXELS}")
    if info["static"] < MIN_STATIC_PIXELS:
        out.append(f"static obstacles' colour: {info['static']} pixels < {MIN_STATIC_PIXELS}")
    if info["moving"] < MIN_MOVING_PIXELS:
        out.append(f"moving obstacle's colour: {info['moving']} pixels < {MIN_MOVING_PIXELS}")
    return out


def changed(a, b):
    """Fraction of pixels that differ by more than 30 in some channel (1.0: different sizes)."""
    import numpy as np

    if a["rgb"].shape != b["rgb"].shape:
        return 1.0
    return float(np.mean(np.abs(a["rgb"] - b["rgb"]).max(axis=-1) > 30))


def external_references(html):
    """src=/href= to http(s) or protocol-relative URLs, <link>s and @import outside the inline
    scripts' code (plotly.js mentions URLs in strings: those load nothing here)."""
    outside = re.sub(r"(?is)(<script\b[^>]*>).*?(</script>)", r"\1\2", html)
    refs = re.findall(r"(?i)\b(?:src|href)\s*=\s*[\"']?\s*(?:https?:)?//[^\s\"'>]*", outside)
    refs += re.findall(r"(?i)<script\b[^>]*\bsrc\s*=[^>]*>", outside)
    refs += re.findall(r"(?i)<link\b[^>]*>", outside)
    refs += re.findall(r"(?i)@import|url\(\s*[\"']?(?:https?:)?//", outside)
    return refs


def main():
    need_matplotlib()  # re-runs this under .venv/bin/python, which also has plotly
    if importlib.util.find_spec("plotly") is None:  # replay.py's dependency, same venv
        print("SKIP: .venv has no plotly: scripts/setup-python.sh could not install "
              "tools/requirements.txt")
        return SKIP_CODE
    sim, out = sys.argv[1], sys.argv[2]
    c = Checks("test_replay")
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(out)

    p = subprocess.run(["bash", INSTALL_BROWSER], capture_output=True, text=True)
    if p.returncode == SKIP_CODE:
        print(f"SKIP: no browser: {p.stderr.strip()}")
        return SKIP_CODE
    if p.returncode != 0 or not p.stdout.strip():
        c.check(False, f"install-browser.sh exit {p.returncode}: {p.stderr.strip()}")
        return c.report()
    browser = p.stdout.strip().splitlines()[-1]

    run_dir = os.path.join(out, "diamond")
    p = subprocess.run([sim, SCENARIO, "--out", run_dir, "--quiet"], capture_output=True,
                       text=True)
    if not c.check(p.returncode == 0, f"iapf_sim exit {p.returncode}: {p.stderr.strip()}"):
        return c.report()
    html = os.path.join(out, "replay.html")
    p = subprocess.run([sys.executable, REPLAY, run_dir, "--out", html, "--max-frames", "100"],
                       capture_output=True, text=True)
    print(p.stdout.strip())
    if not c.check(p.returncode == 0 and os.path.isfile(html),
                   f"replay.py exit {p.returncode}: {p.stderr.strip()}"):
        return c.report()
    c.check("100 frames" in p.stdout, f"replay.py reports 100 frames: {p.stdout.strip()}")
    size = os.path.getsize(html)
    c.check(4_000_000 < size < MAX_BYTES, f"replay.html: {size} bytes in (4 MB, {MAX_BYTES})")
    with open(html, encoding="utf-8") as fh:
        text = fh.read()
    refs = external_references(text)
    c.check(not refs, f"replay.html references nothing outside: {refs[:5]}")
    c.check("<script" in text and "Plotly.newPlot" in text, "replay.html embeds plotly.js")

    # Two slider positions, as a person would look at them.
    shots = {}
    for frag in ("#t=5", "#t=60"):
        png = os.path.join(out, f"replay_t{frag[3:]}.png")
        ok, proc = screenshot(browser, html, frag, png)
        if not c.check(ok, f"chromium screenshot {frag}: exit {proc.returncode}: "
                           f"{proc.stderr.strip()[-500:]}"):
            return c.report()
        info = look(png)
        shots[frag] = info
        bad = problems(info)
        c.check(not bad, f"{frag}: the 3D view is drawn: {bad}")
        if info:
            print(f"{frag}: foreground {info['foreground']:.3f}, UAV pixels {info['uav']}, static "
                  f"{info['static']}, moving {info['moving']} at {info['moving_at']} ({png})")
    a, b = shots["#t=5"], shots["#t=60"]
    if a and b:
        frac = changed(a, b)
        c.check(frac > MIN_CHANGED, f"#t=5 and #t=60 differ: {frac:.4f} of pixels > {MIN_CHANGED}")
        c.check(changed(a, a) == 0.0, "the difference check sees no change in one screenshot")
        if a["moving_at"] and b["moving_at"]:
            shift = ((a["moving_at"][0] - b["moving_at"][0]) ** 2
                     + (a["moving_at"][1] - b["moving_at"][1]) ** 2) ** 0.5
            c.check(shift > MIN_MOVING_SHIFT,
                    f"the moving obstacle moved {shift:.1f} px > {MIN_MOVING_SHIFT}")

    # The glue read the URL: the frame nearest 60 s is shown. The recorded times are 0.5 s apart
    # and decimated to 100 frames, so adjacent frames are 0.5 or 1.0 s apart (the diamond's run
    # length decides which): the nearest frame is at most 0.5 s away.
    proc = run_browser(browser, ["--dump-dom"], "file://" + os.path.abspath(html) + "#t=60")
    m = re.search(r'data-replay-time="([0-9.eE+-]+)"', proc.stdout)
    c.check(m is not None and abs(float(m.group(1)) - 60.0) <= 0.5 + 1e-9,
            f"#t=60 shows the frame at {m.group(1) if m else None} s")

    # The same checks reject pages that do not show the replay.
    empty = os.path.join(out, "empty.html")
    with open(empty, "w") as fh:
        fh.write("<!DOCTYPE html><html><head><meta charset=\"utf-8\"></head><body></body></html>\n")
    broken = [("empty page", empty)]
    raw = open(html, "rb").read()
    start = raw.find(b"Plotly.newPlot")
    for name, cut in (("cut in plotly.js", len(raw) // 2),
                      ("cut in the figure data", start + (len(raw) - start) // 2)):
        path = os.path.join(out, f"truncated_{cut}.html")
        with open(path, "wb") as fh:
            fh.write(raw[:cut])
        broken.append((name, path))
    for name, path in broken:
        png = os.path.splitext(path)[0] + ".png"
        ok, proc = screenshot(browser, path, "#t=60", png)
        bad = problems(look(png)) if ok else ["no screenshot"]
        c.check(bad != [], f"{name}: the checks reject it")
        print(f"{name}: rejected because {bad[:2]}")

    # Links without pairs.csv rows come from --scenario.
    bare = os.path.join(out, "diamond_pairs_none")
    p = subprocess.run([sim, SCENARIO, "--out", bare, "--quiet", "--pairs", "none",
                        "--duration", "5"], capture_output=True, text=True)
    c.check(p.returncode == 0, f"iapf_sim --pairs none exit {p.returncode}")
    p = subprocess.run([sys.executable, REPLAY, bare, "--scenario", SCENARIO, "--max-frames", "5"],
                       capture_output=True, text=True)
    c.check(p.returncode == 0 and "links from the graph of diamond.yaml" in p.stdout,
            f"--pairs none + --scenario: links from the scenario: {p.stdout.strip()} "
            f"{p.stderr.strip()}")
    # The large case of docs/replay.md: 25 UAVs for 300 s stay a reasonable file.
    swarm = os.path.join(out, "swarm25")
    p = subprocess.run([sim, SWARM, "--out", swarm, "--quiet"], capture_output=True, text=True)
    if c.check(p.returncode == 0, f"iapf_sim {SWARM}: exit {p.returncode}"):
        p = subprocess.run([sys.executable, REPLAY, swarm], capture_output=True, text=True)
        path = os.path.join(swarm, "replay.html")
        size = os.path.getsize(path) if os.path.isfile(path) else 0
        print(p.stdout.strip())
        c.check(p.returncode == 0 and "200 frames of 601" in p.stdout and size < MAX_SWARM_BYTES,
                f"25 UAVs x 300 s: 200 of 601 rows as frames, {size} bytes < {MAX_SWARM_BYTES}")
    p = subprocess.run([sys.executable, REPLAY, os.path.join(out, "no_such_run")],
                       capture_output=True, text=True)
    c.check(p.returncode == 2 and "no_such_run" in p.stderr,
            f"a missing run directory: exit {p.returncode} == 2, named: {p.stderr.strip()}")
    return c.report()


if __name__ == "__main__":
    sys.exit(main())
