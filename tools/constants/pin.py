#!/usr/bin/env python3
"""tools/constants/pin.py - which test pins each tuned constant.

Every KERF_TRIM_* and KERF_OFF_* constant of the trimming (kernel/src/trim/)
and the offset driver (kernel/src/offset_*.c, offset_internal.h) is moved in
turn to twice its value, half its value and 0, the kernel rebuilt (only the
file that defines it recompiles) and the kernel tests run on it, then
the rule tests (tests/kernel/test_rules.cpp: each threshold at its
boundary).  A variant
is *caught* when a test fails, crashes or runs past the time limit, and
*survives* when all pass; a constant is pinned when every variant is caught.
With --python FILES, a variant the kernel tests let through is tried on
those pytest files too, against the extension built from the same copy
(its .so beside the package's sources in WORK/pkg).  Prints a line per
variant and, at the end, a table (constant, value, the first failing test
of each variant) for docs/constants.md.

The copy is a git worktree of HEAD in WORK (default /tmp/kerf-pin), built
once in Release; the repository itself is never touched.

    tools/constants/pin.py [--work DIR] [--only NAME,...] [--timeout S] [--tags TAGS]
                           [--python tests/python/test_trim.py,...]
"""
import argparse
import os
import re
import signal
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
FILES = ["kernel/src/trim", "kernel/src/offset_internal.h"] + [
    "kernel/src/" + f for f in sorted(os.listdir(os.path.join(ROOT, "kernel", "src"))) if f.startswith("offset_") and f.endswith(".c")]
DEFINE = re.compile(r"^#define (KERF_(?:TRIM|OFF)_\w+) (\(?-?[0-9][0-9.eE+-]*\)?)\s*$", re.M)
# what a constant's tests are: the trimming's with the tags of regions, the
# driver's with those of curves and offsets (and the bad-input suite for both)
TAGS = {"TRIM": "[trim],[fill],[fillet],[contact],[spike],[badinput],[regression]",
        "OFF": "[offset],[curve],[badinput],[regression],[property]~[trim]~[surface]"}


def constants(root):
    out = []
    for f in FILES:
        path = os.path.join(root, f)
        files = [os.path.join(path, x) for x in sorted(os.listdir(path))] if os.path.isdir(path) else [path]
        for p in files:
            text = open(p).read()
            for m in DEFINE.finditer(text):
                out.append((m.group(1), m.group(2), os.path.relpath(p, root)))
    return out


def variants(value):
    v = float(value.strip("()"))
    integral = re.fullmatch(r"\(?-?\d+\)?", value) is not None
    out = []
    for name, x in (("x2", 2 * v), ("/2", v / 2), ("0", 0.0)):
        if integral:
            x = int(x)
            text = str(x)
        else:
            text = repr(x)
        if x == v:
            continue
        out.append((name, "(" + text + ")" if x < 0 else text))
    return out


def run(cmd, cwd, timeout=None):
    try:
        p = subprocess.run(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=timeout)
        return p.returncode, p.stdout
    except subprocess.TimeoutExpired as e:
        return "timeout", (e.stdout or b"").decode() if isinstance(e.stdout, bytes) else (e.stdout or "")


def first_failure(out):
    """The first failing test case's name in Catch2's console output: the
    first line of the block between two rules before the first failure."""
    k = min([i for i in (out.find("FAILED:"), out.find("due to unexpected"), out.find("due to a fatal")) if i >= 0],
            default=-1)
    if k < 0:
        return "(crashed)"
    blocks = re.findall(r"^-{20,}\n((?:.+\n)+?)-{20,}\n", out[:k], re.M)
    names = [b.splitlines()[0].strip() for b in blocks if not b.startswith(".")]
    return names[-1] if names else "(failed)"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--work", default="/tmp/kerf-pin")
    ap.add_argument("--only", default="")
    ap.add_argument("--timeout", type=float, default=600)
    ap.add_argument("--tags", default="")
    ap.add_argument("--python", default="")
    a = ap.parse_args()
    src, build = os.path.join(a.work, "src"), os.path.join(a.work, "build")
    head = subprocess.run(["git", "rev-parse", "HEAD"], cwd=ROOT, stdout=subprocess.PIPE, text=True).stdout.strip()
    if not os.path.isdir(src):
        os.makedirs(a.work, exist_ok=True)
        subprocess.run(["git", "worktree", "add", "--detach", "-f", src, head], cwd=ROOT, check=True)
    # the copy exactly at the repository's HEAD, whatever an interrupted run left
    subprocess.run(["git", "checkout", "-q", "-f", "--detach", head], cwd=src, check=True)
    # an interrupted run puts the constant back before it goes
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(143))
    if not os.path.isdir(build):
        subprocess.run(["cmake", "-S", src, "-B", build, "-G", "Ninja", "-DCMAKE_BUILD_TYPE=Release",
                        "-DKERF_BUILD_BENCH=OFF", "-DKERF_BUILD_PYTHON=OFF"], check=True, stdout=subprocess.DEVNULL)
    targets = ["--target", "kerf_kernel_tests", "--target", "kerf_rule_tests"]
    subprocess.run(["cmake", "--build", build] + targets, check=True, stdout=subprocess.DEVNULL)
    tests = os.path.join(build, "tests", "kerf_kernel_tests")
    rules = os.path.join(build, "tests", "kerf_rule_tests")
    pyfiles = [x for x in a.python.split(",") if x]
    pybuild, pkg = os.path.join(a.work, "build-py"), os.path.join(a.work, "pkg")
    if pyfiles:
        py = sys.executable
        pbdir = subprocess.run([py, "-m", "pybind11", "--cmakedir"], stdout=subprocess.PIPE, text=True).stdout.strip()
        if not os.path.isdir(pybuild):
            subprocess.run(["cmake", "-S", src, "-B", pybuild, "-G", "Ninja", "-DCMAKE_BUILD_TYPE=Release",
                            "-DKERF_BUILD_PYTHON=ON", "-DKERF_BUILD_TESTS=OFF", "-DKERF_BUILD_BENCH=OFF",
                            "-DPython_EXECUTABLE=" + py, "-Dpybind11_DIR=" + pbdir], check=True,
                           stdout=subprocess.DEVNULL)
        os.makedirs(os.path.join(pkg, "kerf"), exist_ok=True)
        pysrc = os.path.join(src, "bindings", "python", "kerf")
        for f in os.listdir(pysrc):
            dst = os.path.join(pkg, "kerf", f)
            if not os.path.exists(dst):
                os.symlink(os.path.join(pysrc, f), dst)

    def python_tests():
        """The pytest files on the extension built from the copy as it is."""
        rc, out = run(["cmake", "--build", pybuild], src)
        if rc != 0:
            return "build fails"
        for f in os.listdir(os.path.join(pybuild, "bindings", "python")):
            if f.startswith("_kerf") and f.endswith(".so"):
                tmp = os.path.join(pkg, "kerf", f + ".new")
                with open(os.path.join(pybuild, "bindings", "python", f), "rb") as fi, open(tmp, "wb") as fo:
                    fo.write(fi.read())
                os.replace(tmp, os.path.join(pkg, "kerf", f))
        env = dict(os.environ, PYTHONPATH=pkg)
        try:
            p = subprocess.run([sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider"] +
                               [os.path.join(src, f) for f in pyfiles], cwd=src, env=env, stdout=subprocess.PIPE,
                               stderr=subprocess.STDOUT, text=True, timeout=a.timeout)
        except subprocess.TimeoutExpired:
            return "timeout (python)"
        if p.returncode == 0:
            return "survives"
        m = re.search(r"^FAILED (\S+)", p.stdout, re.M)
        return m.group(1).split("/")[-1] if m else "(python failed)"
    only = set(x for x in a.only.split(",") if x)
    rows = []
    for name, value, rel in constants(src):
        if only and name not in only:
            continue
        tags = a.tags or TAGS[name.split("_")[1]]
        path = os.path.join(src, rel)
        original = open(path).read()
        caught = []
        for vname, vtext in variants(value):
            changed = re.sub(r"^#define %s .*$" % name, "#define %s %s" % (name, vtext), original, count=1, flags=re.M)
            open(path, "w").write(changed)
            t0 = time.time()
            try:
                rc, out = run(["cmake", "--build", build] + targets, src)
                if rc != 0:
                    result = "build fails"
                else:
                    rc, out = run([rules, "--reporter", "console", "--abort"], src, a.timeout)
                    if rc == 0:
                        rc, out = run([tests, tags, "--reporter", "console", "--abort"], src, a.timeout)
                    result = "survives" if rc == 0 else ("timeout" if rc == "timeout" else first_failure(out))
                    if result == "survives" and pyfiles:
                        result = python_tests()
            finally:
                open(path, "w").write(original)
            caught.append((vname, vtext, result))
            print("%-28s %-10s %-3s -> %-12s %s (%.0f s)" % (name, value, vname, vtext, result, time.time() - t0), flush=True)
        rows.append((name, value, rel, caught))
    subprocess.run(["cmake", "--build", build] + targets, stdout=subprocess.DEVNULL)
    print("\n| constant | value | file | x2 | /2 | 0 |\n|---|---|---|---|---|---|")
    for name, value, rel, caught in rows:
        cells = {v: r for v, _, r in caught}
        print("| `%s` | %s | %s | %s | %s | %s |" % (name, value, os.path.basename(rel), cells.get("x2", "-"),
                                                 cells.get("/2", "-"), cells.get("0", "-")))
    return 0


if __name__ == "__main__":
    sys.exit(main())
