#!/usr/bin/env python3
"""Worst-case stack depth and code size of a call tree in an ARM Thumb ELF, from its disassembly.

    scripts/arm-stack.py firmware.elf ROOT_SYMBOL [--ci DIR] [--objdump arm-none-eabi-objdump]

For every function: its frame is what its prologue takes from sp (push/stmdb, vpush, sub sp),
found by a linear scan that restores the depth after each return; its calls are bl/blx to a
symbol and tail calls (b/b.w to another function's start). The worst depth of ROOT is
max(own frame, depth at a call + worst depth of the callee), and the chain that attains it is
printed. Library code (newlib's libm, memcpy) is covered the same way, which -fstack-usage cannot
do: it only sees the translation units compiled with it. With --ci DIR, every frame is
cross-checked against GCC's -fcallgraph-info=su files (*.ci) in DIR, and a mismatch fails.
Indirect calls (blx rN), dynamic stack adjustments and recursion are reported and make the
result a lower bound (exit 2). Exit 0 otherwise.
"""
import argparse
import glob
import os
import re
import subprocess
import sys

FUNC_RE = re.compile(r"^([0-9a-f]+) <([^>]+)>:$")
INSN_RE = re.compile(r"^\s*([0-9a-f]+):\s+(\S+)\s*(.*)$")
CALL_RE = re.compile(r"^([0-9a-f]+) <([^>+]+)(\+0x[0-9a-f]+)?>")


def reglist_count(text):
    m = re.search(r"\{([^}]*)\}", text)
    if not m:
        return 0, False
    n, has_pc = 0, False
    for part in m.group(1).split(","):
        part = part.strip()
        if "-" in part:
            a, b = part.split("-")
            n += int(b[1:]) - int(a[1:]) + 1
        elif part:
            n += 1
            has_pc |= part == "pc"
    return n, has_pc


def disassemble(objdump, elf):
    out = subprocess.run([objdump, "-d", "--no-show-raw-insn", elf], check=True,
                         capture_output=True, text=True).stdout
    funcs, order, cur = {}, [], None
    for line in out.splitlines():
        m = FUNC_RE.match(line)
        if m:
            cur = m.group(2)
            funcs[cur] = {"addr": int(m.group(1), 16), "insns": []}
            order.append(cur)
            continue
        m = INSN_RE.match(line)
        if m and cur:
            funcs[cur]["insns"].append((int(m.group(1), 16), m.group(2), m.group(3)))
    return funcs


def analyse(name, f, starts):
    """Frame size, calls [(depth at call, callee)] and problems of one function."""
    depth, frame, calls, problems = 0, 0, [], []
    epi_from = None  # depth where the current epilogue began
    for _, op, args in f["insns"]:
        base = op.split(".")[0]
        grow = release = 0
        ret = False
        if base in ("push", "vpush") or (base == "stmdb" and args.startswith("sp!")):
            n, _ = reglist_count(args)
            grow = n * (8 if "{d" in args else 4)
        elif base in ("pop", "vpop") or (base == "ldmia" and args.startswith("sp!")):
            n, has_pc = reglist_count(args)
            release = n * (8 if "{d" in args else 4)
            ret = has_pc
        elif base in ("sub", "subw") and re.match(r"sp, (sp, )?#", args):
            grow = int(re.search(r"#(\d+)", args).group(1))
        elif base in ("add", "addw") and re.match(r"sp, (sp, )?#", args):
            release = int(re.search(r"#(\d+)", args).group(1))
        elif base == "str" and re.match(r"\w+, \[sp, #-(\d+)\]!", args):
            grow = int(re.search(r"#-(\d+)", args).group(1))
        elif base == "ldr" and args.startswith("pc, [sp]"):
            release, ret = 4, True
        elif base == "ldr" and re.match(r"\w+, \[sp\], #(\d+)", args):
            release = int(re.search(r"#(\d+)", args).group(1))
        elif base == "bx" and args.startswith("lr"):
            ret = True
        elif (base in ("sub", "add", "mov") and args.startswith("sp,")):
            if base == "mov" and epi_from is None:
                epi_from = depth  # frame pointer restore: part of an epilogue
                continue
            problems.append(f"{name}: dynamic stack adjustment '{op} {args}'")
        if grow:
            depth += grow
            frame = max(frame, depth)
            epi_from = None
        if release:
            if epi_from is None:
                epi_from = depth
            depth -= release
        m = CALL_RE.match(args) if base in ("bl", "blx", "b") else None
        if base in ("bl", "blx") and not m:
            problems.append(f"{name}: indirect call '{op} {args}'")
        if m:
            target = m.group(2)
            is_call = base in ("bl", "blx")
            tail = base == "b" and target != name and m.group(3) is None and target in starts
            if is_call or tail:
                calls.append((depth, target))
            if tail:
                ret = True
        if ret:
            if epi_from is not None:
                depth = epi_from
            epi_from = None
        elif not release and not grow and epi_from is not None and base not in ("mov", "vpop"):
            epi_from = None  # not an epilogue after all (sp released mid-function)
    return frame, calls, problems


def read_ci(directory):
    frames = {}
    for path in glob.glob(os.path.join(directory, "*.ci")):
        with open(path, encoding="utf-8", errors="replace") as fh:
            for m in re.finditer(r'node: \{ title: "([^"]*)" label: "[^"]*\\n(\d+) bytes \(static\)"',
                                 fh.read()):
                frames[m.group(1).rsplit(":", 1)[-1]] = int(m.group(2))
    return frames


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("elf")
    ap.add_argument("root", help="mangled name of the root function")
    ap.add_argument("--ci", help="directory of GCC's .ci files to cross-check the frames")
    ap.add_argument("--objdump", default="arm-none-eabi-objdump")
    ap.add_argument("--cxxfilt", default="arm-none-eabi-c++filt")
    ap.add_argument("--nm", default="arm-none-eabi-nm")
    args = ap.parse_args()

    funcs = disassemble(args.objdump, args.elf)
    if args.root not in funcs:
        sys.exit(f"arm-stack: {args.root} not in {args.elf}")
    starts = set(funcs)
    info, problems = {}, []
    for name, f in funcs.items():
        info[name] = analyse(name, f, starts)

    memo, visiting = {}, set()

    def worst(name):
        if name in memo:
            return memo[name]
        if name in visiting:
            problems.append(f"recursion through {name}")
            return 0, [name]
        visiting.add(name)
        if name not in info:
            problems.append(f"{name}: no code in the ELF")
            memo[name] = (0, [name])
            visiting.discard(name)
            return memo[name]
        frame, calls, probs = info[name]
        problems.extend(probs)
        best, chain = frame, [name]
        for depth, callee in calls:
            d, c = worst(callee)
            if depth + d > best:
                best, chain = depth + d, [name] + c
        visiting.discard(name)
        memo[name] = (best, chain)
        return memo[name]

    total, chain = worst(args.root)
    names = subprocess.run([args.cxxfilt], input="\n".join(chain), capture_output=True,
                           text=True).stdout.splitlines() or chain
    print(f"worst-case stack of {names[0]}: {total} bytes, along")
    for name, pretty in zip(chain, names):
        print(f"  {info[name][0]:6d}  {pretty[:150]}")
    reached = set(memo)
    # Code size of everything the root can reach: the flash the step needs (shared functions
    # such as sqrtf included; literal pools are part of each function's symbol size).
    sizes = {}
    for line in subprocess.run([args.nm, "-S", args.elf], check=True, capture_output=True,
                               text=True).stdout.splitlines():
        parts = line.split()
        if len(parts) == 4 and parts[2] in "tTwW":
            sizes[parts[3]] = int(parts[1], 16)
    own = sum(sizes.get(n, 0) for n in reached if n.startswith("_Z"))
    lib = sum(sizes.get(n, 0) for n in reached if not n.startswith("_Z"))
    print(f"code reachable from the root: {own + lib} bytes in {len(reached)} functions "
          f"({own} C++: iapf, Eigen, the root; {lib} C library: "
          f"{', '.join(sorted(n for n in reached if not n.startswith('_Z')))})")
    mismatches = 0
    if args.ci:
        ci = read_ci(args.ci)
        checked = 0
        for name in sorted(reached):
            if name in ci:
                checked += 1
                if ci[name] != info[name][0]:
                    mismatches += 1
                    print(f"  MISMATCH {name}: disassembly {info[name][0]}, -fstack-usage {ci[name]}")
        print(f"frames cross-checked against -fstack-usage: {checked} functions, "
              f"{mismatches} mismatches; {len(reached) - checked} library functions from the "
              f"disassembly only")
    for p in sorted(set(problems)):
        print(f"  WARNING {p}")
    if mismatches:
        return 1
    return 2 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
