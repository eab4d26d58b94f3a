#!/usr/bin/env python3
"""Driver for the cli.output.* ctest cases (tests/cmake/output_integrity.cmake). Standard library.

A run whose output cannot be written must exit non-zero, say clearly what failed, print no
summary, and leave no complete-looking output behind (no trajectories.csv, whose presence means
"the run's output is complete", and no other final file; no *.tmp once it exited normally).

  output_integrity.py tmp_is_directory EXE SCENARIO OUT   trajectories.csv.tmp is a directory
  output_integrity.py dev_full         EXE SCENARIO OUT   trajectories.csv.tmp -> /dev/full
  output_integrity.py fsize            EXE SCENARIO OUT   RLIMIT_FSIZE (ulimit -f): EFBIG with
                                                          SIGXFSZ ignored; killed by SIGXFSZ
                                                          with the default action
  output_integrity.py tmpfs            EXE SCENARIO OUT   a 64 KiB tmpfs fills up mid-run (in a
                                                          private mount namespace; exit 77 =
                                                          skip when mounting is not permitted)
  output_integrity.py empty_file       EXE OUT            a 0-byte scenario file: exit 2, a
                                                          FILE:1:1: message, nothing written

Exit status 0 when every check passed, 1 otherwise (each failed check listed), 77 to skip.
"""

import os
import resource
import shutil
import signal
import subprocess
import sys

FINAL = ["trajectories.csv", "obstacles.csv", "metrics.csv", "pairs.csv", "summary.json"]
# Long enough that trajectories.csv passes the CLI's 1 MiB write buffer, i.e. writes fail mid-run.
LONG_RUN = ["--duration", "200", "--record-interval", "0", "--set", "stop.when_all_arrived=false"]

failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
    return ok


def finish():
    if failures:
        for f in failures:
            print("FAIL: " + f)
        sys.exit(1)
    print("ok")
    sys.exit(0)


def show(rc, out, err):
    return "\n--- exit status %s\n--- stdout:\n%s--- stderr:\n%s" % (rc, out, err)


def run(cmd, timeout=120, **kw):
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=timeout,
                       universal_newlines=True, **kw)
    return p.returncode, p.stdout, p.stderr


def fresh(path):
    shutil.rmtree(path, ignore_errors=True)
    os.makedirs(path)


def stale_result(out_dir):
    """An earlier run's complete-looking result, which a failed run must not leave standing."""
    with open(os.path.join(out_dir, "trajectories.csv"), "w") as f:
        f.write("t,uav,x,y,z,vx,vy,vz,ux,uy,uz,speed,dist_to_target,barrier\n"
                "0,1,0,0,0,0,0,0,0,0,0,0,0,0\n")


def check_failed_run(label, rc, out, err, out_dir, expect, allowed=(), tmp_allowed=False):
    check(rc == 1, "%s: exit status %d, expected 1%s" % (label, rc, show(rc, out, err)))
    for text in expect:
        check(text in err, "%s: stderr lacks %r%s" % (label, text, show(rc, out, err)))
    check(out == "", "%s: a summary was printed although the output failed%s" % (label, show(rc, out, err)))
    check_leftovers(label, out_dir, allowed, tmp_allowed)


def check_leftovers(label, out_dir, allowed=(), tmp_allowed=False, finals=FINAL):
    left = sorted(os.listdir(out_dir)) if os.path.isdir(out_dir) else []
    finals = [f for f in left if f in finals]
    check(not finals, "%s: complete-looking output left in %s: %s" % (label, out_dir, finals))
    if not tmp_allowed:
        tmps = [f for f in left if f.endswith(".tmp") and f not in allowed]
        check(not tmps, "%s: temporary files left in %s: %s" % (label, out_dir, tmps))


# ---------------------------------------------------------------------------------------------

def cmd_tmp_is_directory(exe, scenario, out_dir):
    fresh(out_dir)
    stale_result(out_dir)
    blocker = os.path.join(out_dir, "trajectories.csv.tmp")
    os.makedirs(blocker)
    # Not empty: the CLI's clean-up (std::remove) would otherwise rmdir a directory it never made.
    keep = os.path.join(blocker, "keep")
    open(keep, "w").close()
    rc, out, err = run([exe, scenario, "--quiet", "--out", out_dir])
    check_failed_run("trajectories.csv.tmp is a directory", rc, out, err, out_dir,
                     ["cannot create " + blocker, "Is a directory"],
                     allowed=("trajectories.csv.tmp",))
    check(os.path.isfile(keep), "the pre-existing directory %s was emptied" % blocker)
    # Another file's temporary blocked: the files opened before it are cleaned up too.
    fresh(out_dir)
    blocker = os.path.join(out_dir, "summary.json.tmp")
    os.makedirs(blocker)
    open(os.path.join(blocker, "keep"), "w").close()
    rc, out, err = run([exe, scenario, "--quiet", "--out", out_dir])
    check_failed_run("summary.json.tmp is a directory", rc, out, err, out_dir,
                     ["cannot create " + blocker], allowed=("summary.json.tmp",))


def cmd_dev_full(exe, scenario, out_dir):
    if not os.path.exists("/dev/full"):
        print("SKIP: no /dev/full")
        sys.exit(77)
    for name in ("trajectories.csv", "pairs.csv"):
        fresh(out_dir)
        stale_result(out_dir)
        link = os.path.join(out_dir, name + ".tmp")
        os.symlink("/dev/full", link)
        rc, out, err = run([exe, scenario, "--quiet", "--out", out_dir] + LONG_RUN)
        label = "%s.tmp -> /dev/full" % name
        check_failed_run(label, rc, out, err, out_dir,
                         [link, "No space left on device", "no output written"])
        check(not os.path.lexists(link) or os.path.islink(link),
              "%s: %s replaced by a regular file" % (label, link))


def limit_fsize(ignore_sigxfsz):
    def pre():
        resource.setrlimit(resource.RLIMIT_FSIZE, (65536, 65536))
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN if ignore_sigxfsz else signal.SIG_DFL)
    return pre


def cmd_fsize(exe, scenario, out_dir):
    # SIGXFSZ ignored: write() fails with EFBIG, which the CLI must report.
    fresh(out_dir)
    stale_result(out_dir)
    rc, out, err = run([exe, scenario, "--quiet", "--out", out_dir] + LONG_RUN,
                       preexec_fn=limit_fsize(True), restore_signals=False)
    check_failed_run("ulimit -f 64 KiB, SIGXFSZ ignored", rc, out, err, out_dir,
                     ["cannot write", ".csv.tmp", "File too large", "no output written"])
    # The default action kills the process mid-write: no CSV may look complete (temporaries may
    # remain, their names say they are incomplete). summary.json is not checked here: the
    # recorder commits it first, so a kill while a later file is flushed leaves it standing
    # (trajectories.csv, committed last, is the documented completeness marker).
    fresh(out_dir)
    stale_result(out_dir)
    rc, out, err = run([exe, scenario, "--quiet", "--out", out_dir] + LONG_RUN,
                       preexec_fn=limit_fsize(False))
    check(rc == -signal.SIGXFSZ, "ulimit -f, SIGXFSZ default: exit status %d, expected killed by "
          "SIGXFSZ (%d)%s" % (rc, -signal.SIGXFSZ, show(rc, out, err)))
    check_leftovers("ulimit -f, killed by SIGXFSZ", out_dir, tmp_allowed=True,
                    finals=[f for f in FINAL if f.endswith(".csv")])


def cmd_tmpfs(exe, scenario, out_dir):
    if os.environ.get("IAPF_OUTPUT_TMPFS_INNER") != "1":
        # Re-run in a private mount namespace: the mount vanishes with it, whatever happens.
        if shutil.which("unshare") is None:
            print("SKIP: no unshare(1)")
            sys.exit(77)
        env = dict(os.environ, IAPF_OUTPUT_TMPFS_INNER="1")
        p = subprocess.run(["unshare", "--mount", "--propagation", "private", sys.executable,
                            os.path.abspath(__file__), "tmpfs", exe, scenario, out_dir],
                           env=env, timeout=300)
        if p.returncode not in (0, 1, 77):  # unshare itself refused (EPERM: not root)
            print("SKIP: unshare --mount failed (exit %d), no private mount namespace" % p.returncode)
            sys.exit(77)
        sys.exit(p.returncode)
    fresh(out_dir)
    mount = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64k", "tmpfs", out_dir],
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True)
    if mount.returncode != 0:
        print("SKIP: cannot mount a tmpfs: " + mount.stdout.strip())
        sys.exit(77)
    try:
        stale_result(out_dir)
        rc, out, err = run([exe, scenario, "--quiet", "--out", out_dir] + LONG_RUN)
        check_failed_run("64 KiB tmpfs full", rc, out, err, out_dir,
                         ["cannot write", "No space left on device", "no output written"])
    finally:
        subprocess.run(["umount", out_dir])


def cmd_empty_file(exe, out_dir):
    fresh(out_dir)
    scenario = os.path.join(out_dir, "empty.yaml")
    open(scenario, "w").close()
    run_dir = os.path.join(out_dir, "run")
    rc, out, err = run([exe, scenario, "--quiet", "--out", run_dir])
    check(rc == 2, "empty file: exit status %d, expected 2%s" % (rc, show(rc, out, err)))
    check(scenario + ":1:1: error: uavs: required key missing" in err,
          "empty file: no FILE:1:1: uavs message%s" % show(rc, out, err))
    check("nothing was simulated" in err, "empty file: no 'nothing was simulated'%s" % show(rc, out, err))
    check(not os.path.exists(run_dir), "empty file: the output directory was created")


def main(argv):
    if len(argv) < 3:
        print(__doc__)
        return 2
    cmd, rest = argv[1], argv[2:]
    table = {"tmp_is_directory": cmd_tmp_is_directory, "dev_full": cmd_dev_full,
             "fsize": cmd_fsize, "tmpfs": cmd_tmpfs, "empty_file": cmd_empty_file}
    if cmd not in table:
        print("unknown subcommand " + cmd)
        return 2
    table[cmd](*rest)
    finish()


if __name__ == "__main__":
    sys.exit(main(sys.argv))
