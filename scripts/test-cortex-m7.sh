#!/usr/bin/env bash
# Bare-metal proof of iapf::core on a Cortex-M7 (qemu's mps2-an500 board): one
# iapf::Controller<float>, 20 control steps + integrate() (tests/arm/cortex_m7/main.cpp), built
# with arm-none-eabi-g++ -fno-exceptions -fno-rtti -Os and newlib-nano + semihosting, then:
#   * run under qemu-system-arm; it must print "result: PASS": no heap call during the steps
#     (malloc & co. and _sbrk wrapped, counted), finite state, every message used;
#   * its numbers compared with the same program built for this machine (float and double);
#   * code size (arm-none-eabi-size; the step and what it reaches: scripts/arm-stack.py);
#   * stack: GCC's -fstack-usage frames (.su) and the worst call chain from the disassembly
#     (scripts/arm-stack.py, cross-checked against the .ci call graph), plus the painted
#     high-water mark the firmware measures while it runs;
#   * instructions per control step, counted in a qemu execution trace (not cycles).
# Build directory: $IAPF_M7_BUILD_DIR (default build-cortex-m7/). Exit 77 when the toolchain or
# qemu is missing (ctest SKIP_RETURN_CODE), 1 on any failure.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
root=$PWD
build=${IAPF_M7_BUILD_DIR:-build-cortex-m7}
src=tests/arm/cortex_m7

for tool in arm-none-eabi-g++ arm-none-eabi-size arm-none-eabi-objdump qemu-system-arm python3 \
            g++; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "test-cortex-m7: $tool not found (scripts/install-arm.sh installs it): SKIP" >&2
    exit 77
  fi
done
mkdir -p "$build"
build=$(cd "$build" && pwd)
# .su/.ci files are named after the object: compile inside the build directory.
cd "$build"

arch=(-mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb)
cxxflags=("${arch[@]}" -std=c++17 -fno-exceptions -fno-rtti -Os -ffunction-sections
          -fdata-sections -fstack-usage -fcallgraph-info=su -Wall -Wextra -Wpedantic -Werror
          --specs=nano.specs -I"$root/include" -isystem /usr/include/eigen3)
# newlib-nano + librdimon (semihosting); startup.cpp replaces the C run-time start files; every
# entry into the allocator is wrapped so the firmware can count heap calls.
ldflags=("${arch[@]}" --specs=nano.specs --specs=rdimon.specs -nostartfiles
         -T "$root/$src/mps2_an500.ld" -Wl,--gc-sections -Wl,-Map=firmware.map -u _printf_float
         -Wl,--wrap=malloc,--wrap=_malloc_r,--wrap=calloc,--wrap=_calloc_r
         -Wl,--wrap=realloc,--wrap=_realloc_r,--wrap=_sbrk)

t0=$SECONDS
rm -f ./*.o ./*.su ./*.ci firmware.elf
arm-none-eabi-g++ "${cxxflags[@]}" -c "$root/$src/main.cpp" -o main.o
arm-none-eabi-g++ "${cxxflags[@]}" -c "$root/$src/startup.cpp" -o startup.o
arm-none-eabi-g++ "${ldflags[@]}" main.o startup.o -o firmware.elf
echo "== Cortex-M7 firmware built in $((SECONDS - t0)) s"

echo "== size (arm-none-eabi-size firmware.elf)"
arm-none-eabi-size firmware.elf
step_sym=_ZNK4iapf10ControllerIfNS_18ClosedFormDistanceEE4stepERKNS_12ControlInputIfEE
root_sym=_Z12control_stepRKN4iapf10ControllerIfNS_18ClosedFormDistanceEEERKNS_12ControlInputIfEE
step_hex=$(arm-none-eabi-nm -S firmware.elf | awk -v s="$step_sym" '$4 == s {print $2}')
step_size=$((16#${step_hex:-0}))
echo "Controller<float>::step itself: ${step_size} bytes of code"

echo "== stack (-fstack-usage frames of the step; worst chain from the disassembly)"
grep -h 'Controller<S, Distance>::step\|control_step' main.su | sed 's/^/  /'
stack_rc=0
python3 "$root/scripts/arm-stack.py" firmware.elf "$root_sym" --ci . || stack_rc=$?
if [[ $stack_rc -eq 1 ]]; then
  echo "test-cortex-m7: the disassembly's frames disagree with -fstack-usage" >&2
  exit 1
fi
# Exit 2: an indirect call, recursion or dynamic stack adjustment is reachable from the step, so
# the figure above is only a lower bound (docs/embedding.md claims none is reachable). Printing
# it as a warning let assert()'s printf into the step's reach unnoticed (session 8).
if [[ $stack_rc -ne 0 ]]; then
  echo "test-cortex-m7: the step's worst-case stack is unbounded (exit $stack_rc, see WARNING)" >&2
  exit 1
fi

echo "== run: qemu-system-arm -M mps2-an500 (semihosting)"
run_rc=0
timeout 120 qemu-system-arm -M mps2-an500 -nographic -semihosting-config enable=on,target=native \
  -kernel firmware.elf > firmware.out 2>&1 || run_rc=$?
cat firmware.out
if [[ $run_rc -ne 0 ]] || ! grep -qx 'result: PASS' firmware.out; then
  echo "test-cortex-m7: the firmware failed (exit $run_rc)" >&2
  exit 1
fi

echo "== the same program on this machine (g++, float and double)"
for s in float double; do
  g++ -std=c++17 -O2 -Wall -Wextra -Wpedantic -Werror -I"$root/include" -isystem /usr/include/eigen3 \
    -DIAPF_FW_SCALAR=$s "$root/$src/main.cpp" "$root/$src/host.cpp" -o host_$s
  ./host_$s > host_$s.out
done
# Tolerance: relative 1e-4, per vector, against its largest component (a component near zero,
# like the first acceleration's z = 3e-4 next to x = 80 m/s^2, is pure cancellation and would
# make a per-component relative test meaningless). Float's unit roundoff is 6e-8; one step is a
# few hundred operations, newlib's and glibc's powf/expf/atan2/sqrtf may differ by an ulp or two,
# and 20 steps of the damped, non-chaotic dynamics do not amplify that: agreement to ~1e-6 is
# expected (measured: ~1e-7). 1e-4 leaves two orders of margin for compiler and library changes
# while any real defect (a wrong branch, a miscompiled kernel, an uninitialised value) moves the
# results by 1e-2 or more. The double build is checked with the same bound: float must not cost
# accuracy that matters for this flight.
python3 - firmware.out host_float.out host_double.out <<'PY'
import sys
def read(path):
    out = {}
    for line in open(path):
        parts = line.split()
        if len(parts) >= 4 and parts[0] in ("acceleration[0]", "position[20]", "velocity[20]"):
            out[parts[0]] = [float(v) for v in parts[1:4]]
        elif len(parts) >= 5 and parts[0] == "busy":
            out["busy " + parts[1]] = [float(v) for v in parts[2:5]]
    return out
fw, tol, ok = read(sys.argv[1]), 1e-4, True
for ref_path in sys.argv[2:]:
    ref = read(ref_path)
    for key in ("acceleration[0]", "position[20]", "velocity[20]", "busy acceleration",
                "busy repulsive"):
        a, b = fw.get(key), ref.get(key)
        if a is None or b is None:
            print(f"  {key}: missing in {ref_path if b is None else sys.argv[1]}"); ok = False; continue
        scale = max(abs(v) for v in b) or 1.0
        rel = max(abs(x - y) for x, y in zip(a, b)) / scale
        good = rel <= tol
        ok &= good
        print(f"  {key:17s} firmware {a} vs {ref_path.split('/')[-1][:-4]} {b}: "
              f"relative {rel:.2e} {'<=' if good else '>'} {tol:g}")
sys.exit(0 if ok else 1)
PY

echo "== instructions per control step (qemu -singlestep -d exec trace; not cycles)"
begin=$(arm-none-eabi-nm firmware.elf | awk '$3 == "fw_mark_begin" {print $1}')
end=$(arm-none-eabi-nm firmware.elf | awk '$3 == "fw_mark_end" {print $1}')
trace_rc=0
timeout 300 qemu-system-arm -M mps2-an500 -nographic -semihosting-config enable=on,target=native \
  -kernel firmware.elf -singlestep -d exec,nochain -D trace.log > /dev/null 2>&1 || trace_rc=$?
if [[ $trace_rc -eq 0 ]]; then
  python3 - trace.log "$begin" "$end" <<'PY' || echo "  (could not count instructions)"
import re, sys
begin, end = int(sys.argv[2], 16), int(sys.argv[3], 16)
counts, n = [], None
pat = re.compile(r"Trace \d+: \S+ \[[0-9a-f]+/([0-9a-f]+)/")
for line in open(sys.argv[1]):
    m = pat.match(line)
    if not m:
        continue
    pc = int(m.group(1), 16)
    if pc == begin:
        n = 0
    elif pc == end and n is not None:
        counts.append(n - 1)  # minus fw_mark_begin's own return
        n = None
    elif n is not None:
        n += 1
if len(counts) < 2:
    sys.exit(1)
flight, busy = counts[:-1], counts[-1]
print(f"  flight, {len(flight)} steps: {min(flight)}..{max(flight)} instructions per step "
      f"(mean {sum(flight) / len(flight):.0f}); busy step (12 obstacles in range): {busy}; "
      f"the call of control_step included")
PY
else
  echo "  (qemu trace failed: $trace_rc)"
fi
rm -f trace.log
echo "== Cortex-M7: PASS ($((SECONDS - t0)) s)"
