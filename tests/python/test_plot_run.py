#!/usr/bin/env python3
"""python.plot_run: tools/plot_run.py on a short run draws four genuine PNGs.

    test_plot_run.py RUN_DIR OUT_DIR

Checks every PNG: exists, PNG signature, > 20 kB, loads with matplotlib.image, not a single
colour, pixel standard deviation > 0.05 (on 0..1), a few hundred distinct colours. Also: --only
and --prefix write just the asked figure under the prefixed name; --format svg / pdf write
vector files (signature, size); --dpi 50 halves the PNG's pixels; a run directory without
pairs.csv makes plot_run exit 2 with a message naming pairs.csv, and writes nothing.
"""
import os
import shutil
import subprocess
import sys

from venv_python import ROOT, Checks, need_matplotlib


PLOT = os.path.join(ROOT, "tools", "plot_run.py")
NAMES = ["fig4_trajectories.png", "fig5_relative_position.png", "fig6_velocity.png",
         "metrics.png"]
MIN_BYTES = 20_000
MIN_STD = 0.05
MIN_COLOURS = 200


def png_checks(c, path):
    import numpy as np
    from matplotlib import image

    if not c.check(os.path.isfile(path), f"{path} exists"):
        return
    size = os.path.getsize(path)
    c.check(size > MIN_BYTES, f"{path}: {size} bytes > {MIN_BYTES}")
    with open(path, "rb") as fh:
        c.check(fh.read(8) == b"\x89PNG\r\n\x1a\n", f"{path}: PNG signature")
    try:
        img = image.imread(path)
    except Exception as e:  # noqa: BLE001
        c.check(False, f"{path}: matplotlib.image.imread: {e}")
        return
    rgb = img[..., :3] if img.ndim == 3 else img
    std = float(np.std(rgb))
    q = np.round(np.atleast_3d(rgb) * 255).astype(np.uint32)
    packed = q[..., 0] << 16 | q[..., -1] << 8 | q[..., q.shape[-1] // 2]
    colours = len(np.unique(packed))
    c.check(img.shape[0] >= 400 and img.shape[1] >= 600, f"{path}: size {img.shape[:2]}")
    c.check(std > MIN_STD, f"{path}: pixel std {std:.3f} > {MIN_STD}")
    c.check(colours >= MIN_COLOURS, f"{path}: {colours} distinct colours >= {MIN_COLOURS}")
    print(f"{os.path.basename(path)}: {size} bytes, {img.shape[1]}x{img.shape[0]}, "
          f"std {std:.3f}, {colours} colours")


def main():
    need_matplotlib()  # here, not at import: harmless if a test collector imports this file
    run_dir, out_dir = sys.argv[1], sys.argv[2]
    c = Checks("test_plot_run")
    shutil.rmtree(out_dir, ignore_errors=True)

    p = subprocess.run([sys.executable, PLOT, run_dir, "--out", out_dir, "--title",
                        "ctest python.plot_run"], capture_output=True, text=True)
    c.check(p.returncode == 0, f"plot_run exit {p.returncode}: {p.stderr.strip()}")
    printed = [os.path.basename(x) for x in p.stdout.split()]
    c.check(printed == NAMES, f"plot_run prints the four paths: {printed}")
    for n in NAMES:
        png_checks(c, os.path.join(out_dir, n))

    only = os.path.join(out_dir, "only")
    p = subprocess.run([sys.executable, PLOT, run_dir, "--out", only, "--prefix", "x_",
                        "--only", "fig6"], capture_output=True, text=True)
    c.check(p.returncode == 0, f"--only fig6 exit {p.returncode}: {p.stderr.strip()}")
    c.check(sorted(os.listdir(only)) == ["x_fig6_velocity.png"] if os.path.isdir(only) else False,
            "--only fig6 --prefix x_ writes only x_fig6_velocity.png")

    # Vector figures and the resolution option.
    for fmt, magic in (("svg", b"<?xml"), ("pdf", b"%PDF-")):
        vec = os.path.join(out_dir, fmt)
        p = subprocess.run([sys.executable, PLOT, run_dir, "--out", vec, "--format", fmt,
                            "--only", "fig6,metrics"], capture_output=True, text=True)
        c.check(p.returncode == 0, f"--format {fmt} exit {p.returncode}: {p.stderr.strip()}")
        names = sorted(os.listdir(vec)) if os.path.isdir(vec) else []
        c.check(names == [f"fig6_velocity.{fmt}", f"metrics.{fmt}"], f"--format {fmt}: {names}")
        for n in names:
            path = os.path.join(vec, n)
            with open(path, "rb") as fh:
                head = fh.read(2048)
            size = os.path.getsize(path)
            c.check(head.startswith(magic) and size > 10_000,
                    f"{n}: starts with {magic!r}, {size} bytes > 10000")
            if fmt == "svg":
                c.check(b"<svg" in head, f"{n}: an <svg> element")
    dpi = os.path.join(out_dir, "dpi50")
    p = subprocess.run([sys.executable, PLOT, run_dir, "--out", dpi, "--only", "fig6", "--dpi",
                        "50"], capture_output=True, text=True)
    c.check(p.returncode == 0, f"--dpi 50 exit {p.returncode}: {p.stderr.strip()}")
    try:
        from matplotlib import image
        full = image.imread(os.path.join(out_dir, "fig6_velocity.png")).shape[:2]
        half = image.imread(os.path.join(dpi, "fig6_velocity.png")).shape[:2]
        c.check(half == (full[0] // 2, full[1] // 2), f"--dpi 50: {half} is half of {full}")
    except OSError as e:
        c.check(False, f"--dpi 50: {e}")
    p = subprocess.run([sys.executable, PLOT, run_dir, "--out", dpi, "--format", "gif"],
                       capture_output=True, text=True)
    c.check(p.returncode == 2, f"--format gif: exit {p.returncode} == 2 (usage error)")

    broken = os.path.join(out_dir, "no_pairs_run")
    shutil.copytree(run_dir, broken)
    os.remove(os.path.join(broken, "pairs.csv"))
    broken_out = os.path.join(out_dir, "no_pairs_plots")
    p = subprocess.run([sys.executable, PLOT, broken, "--out", broken_out],
                       capture_output=True, text=True)
    c.check(p.returncode == 2, f"without pairs.csv: exit {p.returncode} == 2")
    c.check("pairs.csv" in p.stderr, f"without pairs.csv: the message names it: {p.stderr!r}")
    c.check(not os.path.exists(broken_out) or not os.listdir(broken_out),
            "without pairs.csv: no figure written")
    return c.report()


if __name__ == "__main__":
    sys.exit(main())
