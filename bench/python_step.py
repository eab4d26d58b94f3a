#!/usr/bin/env python3
"""The cost of one Controller.step call from Python, against the same step inside C++.

    PYTHONPATH=build/python .venv/bin/python bench/python_step.py [--repeat 7] [--calls 20000]

UAV 1 of scenarios/diamond.yaml (A4) at t = 0: 2 neighbour messages, 3 UAVs sensed, the 9
obstacles; float64 and float32. For each: the median over --repeat rounds of
  python      seconds per ctl.step(t, state, messages, sensed, obstacles) in a Python loop
              (timeit), returning a new (3,) array
  python_out  the same with out= (u written into a caller's array, no allocation)
  buffers     seconds per ctl.step_buffers(t, k, m, o) on the controller's own buffers
  cpp         seconds per step of Controller.time_steps(): n steps of the same converted
              input in a C++ loop (the step itself, no Python)
and the overhead python - cpp. Prints a Markdown table (docs/python.md, docs/performance.md),
and the cost of numpy.empty(3) from Python measured the same way (what any call returning a new
array pays at least).
"""
import argparse
import os
import statistics
import sys
import timeit
from pathlib import Path

import numpy as np

import iapf

ROOT = Path(__file__).resolve().parents[1]


def inputs(sc, dtype):
    uavs = sc.uavs
    me = uavs[0]
    ctl = sc.controller(1, dtype=dtype)
    msgs = np.array([[u["id"], 0.0, *u["position"], *u["velocity"], *u["formation_offset"],
                      *u["expected_velocity"]] for u in uavs if u["id"] in ctl.neighbours],
                    dtype=dtype)
    sensed = np.array([[u["id"], *u["position"], *u["velocity"], 1.0] for u in uavs[1:]],
                      dtype=dtype)
    import yaml
    with open(ROOT / "scenarios" / "diamond.yaml") as f:
        doc = yaml.safe_load(f)
    shapes = iapf.OBSTACLE_SHAPES
    obst = np.array([[shapes[o["type"]], *o["position"], o["radius"], o.get("height", 1.0),
                      *(o.get("velocity") or [0, 0, 0]), 0.0] for o in doc["obstacles"]],
                    dtype=dtype)
    state = np.concatenate([me["position"], me["velocity"]]).astype(dtype)
    return ctl, state, msgs, sensed, obst


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--calls", type=int, default=20000)
    a = ap.parse_args(argv)
    sc = iapf.load_scenario(ROOT / "scenarios" / "diamond.yaml")
    print(f"load average before: {' '.join(f'{x:.2f}' for x in os.getloadavg())}", file=sys.stderr)
    rows = []
    for dtype in (np.float64, np.float32):
        ctl, state, msgs, sensed, obst = inputs(sc, dtype)
        t = dtype(0.0)
        out = np.zeros(3, dtype=dtype)
        step = ctl.step
        assert np.all(np.isfinite(step(t, state, msgs, sensed, obst)))
        ctl.reserve(len(msgs), len(sensed), len(obst))
        ctl.state[:], ctl.messages[:], ctl.sensed[:], ctl.obstacles[:] = state, msgs, sensed, obst
        k, m, o = len(msgs), len(sensed), len(obst)
        sb = ctl.step_buffers
        assert np.array_equal(sb(t, k, m, o), step(t, state, msgs, sensed, obst))
        py, py_out, py_buf, cpp = [], [], [], []
        for _ in range(a.repeat):
            py_buf.append(timeit.timeit(lambda: sb(t, k, m, o), number=a.calls) / a.calls)
            py.append(timeit.timeit(lambda: step(t, state, msgs, sensed, obst),
                                    number=a.calls) / a.calls)
            py_out.append(timeit.timeit(lambda: step(t, state, msgs, sensed, obst, out=out),
                                        number=a.calls) / a.calls)
            cpp.append(ctl.time_steps(t, state, msgs, sensed, obst, n=a.calls * 5))
        # timeit's lambda adds one Python call; measure it to report the step call alone
        empty = statistics.median(timeit.timeit(lambda: None, number=a.calls) / a.calls
                                  for _ in range(a.repeat))
        # the floor of any call returning a new array: numpy.empty(3, dtype) from Python
        npe, dt = np.empty, np.dtype(dtype)
        alloc = statistics.median(timeit.timeit(lambda: npe(3, dt), number=a.calls) / a.calls
                                  for _ in range(a.repeat))
        med = {n: statistics.median(v) for n, v in (("python", py), ("python_out", py_out),
                                                    ("buffers", py_buf), ("cpp", cpp))}
        rows.append((np.dtype(dtype).name, med["cpp"], med["python"] - empty,
                     med["python_out"] - empty, med["buffers"] - empty, empty, alloc - empty))
    print("| dtype | C++ step | `step(arrays)` | overhead | `step(arrays, out=)` | overhead | "
          "`step_buffers()` | overhead |")
    print("|---|---|---|---|---|---|---|---|")
    us = lambda x: f"{x * 1e6:.3f} µs"  # noqa: E731
    for name, cpp, py, py_out, buf, empty, alloc in rows:
        print(f"| {name} | {us(cpp)} | {us(py)} | {us(py - cpp)} | {us(py_out)} | "
              f"{us(py_out - cpp)} | {us(buf)} | {us(buf - cpp)} |")
    print(f"\n(medians of {a.repeat} rounds of {a.calls} calls; the loop's own lambda call, "
          f"{rows[0][5] * 1e9:.0f} ns, is subtracted; numpy.empty(3) from Python, measured the "
          f"same way: {rows[0][6] * 1e9:.0f} ns float64, {rows[1][6] * 1e9:.0f} ns float32)")
    print(f"load average after: {' '.join(f'{x:.2f}' for x in os.getloadavg())}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
