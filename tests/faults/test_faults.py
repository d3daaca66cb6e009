#!/usr/bin/env python3
"""Nothing lost: signals, full or unwritable output, a plugin whose destructor throws, and reruns.

  test_faults.py TRACKDYN SOURCE_DIR TEST_PLUGIN_DIR      (ctest: faults)

For every command that writes a results folder (run, lab, frf, fit, extract, campaign, diagnose):
  - SIGINT and SIGTERM while it runs (and for `run` SIGHUP, SIGQUIT, SIGUSR1, and SIGPIPE when the
    reader of its output goes away, as with `| head`): exit code 128 + signal, one "error: interrupted by SIG..."
    line, and nothing that looks like a result (no OUT, no hidden .OUT.tmp-*); `run --keep-partial`
    keeps OUT.partial with a PARTIAL marker naming the signal, and no OUT;
  - a full disk (a file size limit with SIGXFSZ ignored: writes fail with EFBIG, as on a full
    disk): exit code != 0, one "error: ... write failed ..." line naming the file, nothing left;
  - an output path under a regular file (ENOTDIR): one clear error line, nothing left.
Also: a temporary left by a killed process is removed by the next run into the same output; a law whose destructor throws does not bring trackdyn down (the SDK drops the exception, the
ABI's destroy has no status); and `trackdyn run OUT/scenario.toml` (the copy run.json points to)
reproduces every result file byte for byte.
"""
import json
import os
import resource
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

BIN, SRC, TPD = str(Path(sys.argv[1]).resolve()), Path(sys.argv[2]).resolve(), Path(sys.argv[3]).resolve()
ENV = {k: v for k, v in os.environ.items() if k != "TRACKDYN_PLUGIN_PATH"}
WORK = Path(tempfile.mkdtemp(prefix="trackdyn_faults."))
FAILURES = []

# A continuous track; length, duration and time step set the run's length.
SCENARIO = """[track]
length = {length}
[foundation]
type = "{type}"
{foundation}
[vehicle]
mass = 750.0
static_load = 55e3
speed = 50.0
[integrator]
time_step = {dt}
duration = {duration}
[output]
probes = [{{ name = "midspan", position = 10.0 }}]
"""
CONTINUOUS = 'stiffness = 80e6\ndamping = 1e3'
# A lab protocol: NCASES frequencies of a Zener law on the bench.
LAB = """[law]
law = "zener_preload"
[law.parameters]
k1_0 = 62e6
k2_0 = 9.6e6
c2_0 = 0.7e6
x = 0.21
preload_measure = "per_support"
[sample]
length = 0.75
[protocol]
control = "force"
preloads = [6e3]
amplitudes = [1e3]
frequencies = {frequencies}
cycles = 4
settle_cycles = 4
"""


# A synthetic campaign of 480 tests with their time histories.
CAMPAIGN = """[draw]
effects = ["amplitude_dependence"]
seed = 3
[protocol]
sample_length = 0.75
preloads = [6e3, 20e3, 40e3, 55e3]
frequencies = [%s]
amplitudes = [1e3, 2.5e3, 5e3]
[noise]
relative = 0.01
seed = 1
[output]
histories = true
""" % ", ".join(str(1.0 + 0.5 * i) for i in range(40))


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        FAILURES.append(what)
    return ok


def leftovers(out):
    found = [p for p in (out, Path(str(out) + ".partial")) if p.exists()]
    return found + sorted(out.parent.glob("." + out.name + ".tmp-*")) + sorted(out.parent.glob("." + out.name + ".old-*"))


def write(path, text):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


def inputs():
    """Each writer command with an input that runs for a while (several seconds when not interrupted)."""
    d = WORK / "inputs"
    long_run = write(d / "long.toml", SCENARIO.format(length=100.0, type="continuous", foundation=CONTINUOUS,
                                                      dt="5e-6", duration="1.5"))
    lab = write(d / "lab.toml", LAB.format(frequencies=[1.0 + 0.05 * i for i in range(400)]))
    campaign = write(d / "campaign.toml", CAMPAIGN)
    table = d / "table" / "table.csv"
    subprocess.run([BIN, "lab", str(write(d / "lab_small.toml", LAB.format(frequencies=[1.0, 3.0, 5.0, 10.0]))),
                    "--out", str(table.parent), "--quiet"], check=True, env=ENV, capture_output=True)
    # Histories: many long records (extract reduces each by least squares).
    hist = d / "histories"
    hist.mkdir()
    index = ["[measured]", "sample_length = 0.75"]
    import math
    for k in range(60):
        f = 1.0 + 0.1 * k
        rows = ["time_s,force_N,displacement_m"]
        for i in range(20000):
            t = i / 4000.0
            F = 1000.0 * math.sin(2 * math.pi * f * t)
            u = 1000.0 / 6.5e7 * math.sin(2 * math.pi * f * t - 0.05)  # lags the force: dissipative
            rows.append("%.8g,%.8g,%.8g" % (t, F, u))
        (hist / f"h{k}.csv").write_text("\n".join(rows) + "\n")
        index += ["[[test]]", f'file = "h{k}.csv"', f"frequency = {f}", "amplitude = 1000.0"]
    write(hist / "index.toml", "\n".join(index) + "\n")
    return {
        "run": ["run", str(long_run)],
        "lab": ["lab", str(lab)],
        "frf": ["frf", str(SRC / "scenarios/seed/ers_frf.toml"), "--jobs", "1"],
        "fit": ["fit", str(table), "--config", str(SRC / "scenarios/seed/ers_fit.toml"), "--no-figure"],
        "extract": ["extract", str(hist / "index.toml")],
        "campaign": ["campaign", str(campaign)],
        "diagnose": ["diagnose", str(SRC / "scenarios/diagnose/ers_campaign/table.csv"), "--no-figure"],
    }


def signal_test(name, args, sig, keep_partial=False):
    out = WORK / f"sig_{name}_{sig.name}{'_keep' if keep_partial else ''}" / "out"
    out.parent.mkdir()
    cmd = [BIN] + args + ["--out", str(out), "--quiet"] + (["--keep-partial"] if keep_partial else [])
    label = f"{name}: {sig.name}{' --keep-partial' if keep_partial else ''}"
    p = subprocess.Popen(cmd, env=ENV, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    t0 = time.monotonic()
    # Signal once the results are being written (the hidden temporary exists) or after 1 s.
    while time.monotonic() - t0 < 1.0 and p.poll() is None:
        if list(out.parent.glob(".out.tmp-*")):
            break
        time.sleep(0.02)
    if not check(p.poll() is None, f"{label}: still running when the signal is sent"):
        p.communicate()
        return
    p.send_signal(sig)
    try:
        _, err = p.communicate(timeout=60)
    except subprocess.TimeoutExpired:
        p.kill()
        check(False, f"{label}: still running 60 s after the signal")
        return
    lines = [l for l in err.splitlines() if "partial results kept in" not in l]
    check(p.returncode == 128 + sig.value, f"{label}: exit code {p.returncode} == {128 + sig.value}")
    check(len(lines) == 1 and lines[0].startswith(f"error: interrupted by {sig.name}"),
          f"{label}: one line 'error: interrupted by {sig.name}': {err.strip()!r}")
    partial = Path(str(out) + ".partial")
    if keep_partial:
        marker = partial / "PARTIAL_RESULTS_README.txt"
        check(marker.is_file() and "PARTIAL" in marker.read_text() and sig.name in marker.read_text(),
              f"{label}: OUT.partial holds a PARTIAL marker naming {sig.name}")
        shutil.rmtree(partial, ignore_errors=True)
    left = leftovers(out)
    check(not left, f"{label}: nothing left that looks like results {[str(x) for x in left]}")


def pipe_closed_test(args):
    """`trackdyn run ... | head -1`: the reader goes away, the next progress line raises SIGPIPE; the
    run stops like an interrupted one (exit 141, one error line) and leaves nothing behind."""
    out = WORK / "sig_pipe" / "out"
    out.parent.mkdir()
    p = subprocess.Popen([BIN] + args + ["--out", str(out)], env=ENV, stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    first = p.stdout.readline()
    p.stdout.close()  # what head does after its line
    try:
        err = p.stderr.read()
        p.wait(timeout=60)
    except subprocess.TimeoutExpired:
        p.kill()
        check(False, "run | head -1: still running 60 s after the pipe closed")
        return
    check(bool(first), f"run | head -1: a first line was read ({first.strip()!r})")
    check(p.returncode == 128 + signal.SIGPIPE.value, f"run | head -1: exit code {p.returncode} == 141")
    check(err.strip().startswith("error: interrupted by SIGPIPE"), f"run | head -1: 'error: interrupted by SIGPIPE': {err.strip()!r}")
    left = leftovers(out)
    check(not left, f"run | head -1: nothing left that looks like results {[str(x) for x in left]}")


def stale_temporary_test(args):
    """A temporary left by a process that died without unwinding (SIGKILL) is removed by the next
    run into the same output; one of a live process is not."""
    d = WORK / "stale"
    out = d / "out"
    d.mkdir()
    dead = subprocess.Popen(["true"])
    dead.wait()
    host = os.uname().nodename.replace("/", "_")
    stale = [d / f".out.tmp-{dead.pid}@{host}", d / f".out.tmp-{dead.pid}", d / f".out.old-{dead.pid}@{host}"]
    live = d / f".out.tmp-{os.getpid()}@{host}"
    for folder in stale + [live]:
        write(folder / "probe_midspan.csv", "time_s\n")
    p = subprocess.run([BIN] + args + ["--out", str(out), "--quiet"], env=ENV, capture_output=True, text=True)
    check(p.returncode == 0 and (out / "run.json").is_file(), f"stale temporaries: the run completes ({p.stderr.strip()!r})")
    check(not any(f.exists() for f in stale), "stale temporaries of dead processes are removed")
    check(live.is_dir(), "the temporary of a live process is kept")
    shutil.rmtree(live, ignore_errors=True)


def full_disk_test(name, args, limit):
    out = WORK / f"full_{name}" / "out"
    out.parent.mkdir()

    def small_files():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # writes beyond the limit fail with EFBIG
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))

    p = subprocess.run([BIN] + args + ["--out", str(out), "--quiet"], env=ENV, capture_output=True, text=True,
                       preexec_fn=small_files, timeout=300)
    lines = p.stderr.splitlines()
    check(p.returncode != 0, f"{name}: disk full: exit code {p.returncode} != 0")
    check(len(lines) == 1 and lines[0].startswith("error: ") and "write failed" in lines[0] and "File too large" in lines[0],
          f"{name}: disk full: one 'error: ... write failed ... File too large' line: {p.stderr.strip()!r}")
    left = leftovers(out)
    check(not left, f"{name}: disk full: nothing left {[str(x) for x in left]}")


def not_a_directory_test(name, args):
    blocker = write(WORK / f"notdir_{name}" / "a_file", "not a folder\n")
    out = blocker / "out"
    p = subprocess.run([BIN] + args + ["--out", str(out), "--quiet"], env=ENV, capture_output=True, text=True)
    lines = p.stderr.splitlines()
    check(p.returncode != 0 and len(lines) == 1 and lines[0].startswith("error: cannot create ") and "Not a directory" in lines[0],
          f"{name}: output under a regular file: one 'error: cannot create ...: Not a directory' line: {p.stderr.strip()!r}")
    check(blocker.read_text() == "not a folder\n" and sorted(blocker.parent.iterdir()) == [blocker],
          f"{name}: output under a regular file: nothing written")


def destroy_throws_test():
    scenario = write(WORK / "destroy" / "destroy.toml", SCENARIO.format(
        length=20.0, type="nodal", foundation='law = "test_throwing"\n[foundation.parameters]\nk = 8e7\nfail_in = "destroy"',
        dt="2e-5", duration="0.01"))
    out = scenario.parent / "out"
    p = subprocess.run([BIN, "run", str(scenario), "--out", str(out), "--quiet", "--plugin-dir", str(TPD / "throwing")],
                       env=ENV, capture_output=True, text=True)
    check(p.returncode == 0 and (out / "run.json").is_file() and (out / "probe_midspan.csv").is_file(),
          f"a law whose destructor throws: the run completes (exit {p.returncode}, {p.stderr.strip()!r})")


def rerun_test():
    d = WORK / "rerun"
    study = write(d / "study.toml", SCENARIO.format(length=20.0, type="continuous", foundation=CONTINUOUS, dt="2e-5", duration="0.05")
                  + '\n[[variants]]\nname = "soft"\n[variants.foundation]\nstiffness = 60e6\n'
                  + '\n[[variants]]\nname = "stiff"\n[variants.foundation]\nstiffness = 100e6\n')
    first, second = d / "first", d / "second"
    subprocess.run([BIN, "run", str(study), "--out", str(first), "--quiet"], env=ENV, check=True, capture_output=True)
    study.write_text("# edited after the run: the copy in the results still reproduces them\n")
    run_json = json.loads((first / "soft" / "run.json").read_text())
    copy = (first / "soft" / run_json["scenario_copy"]).resolve()
    check(copy == (first / "scenario.toml").resolve() and copy.is_file(), "run.json names the scenario copy")
    p = subprocess.run([BIN, "run", str(copy), "--out", str(second), "--quiet"], env=ENV, capture_output=True, text=True)
    check(p.returncode == 0, f"rerun from the copy: exit {p.returncode} {p.stderr.strip()!r}")
    files = sorted(f.relative_to(first) for f in first.rglob("*") if f.is_file())
    differ = []
    for f in files:
        a, b = first / f, second / f
        if f.name in ("run.json", "study.json"):  # timings, host and time stamps differ; the rest must not
            ja, jb = json.loads(a.read_text()), json.loads(b.read_text())
            for k in ("timings_s", "finished_utc", "command_line", "scenario_file"):
                ja.pop(k, None)
                jb.pop(k, None)
            if ja != jb:
                differ.append(str(f))
        elif not b.is_file() or a.read_bytes() != b.read_bytes():
            differ.append(str(f))
    check(len(files) >= 9 and not differ, f"rerun from the copy: {len(files)} files identical (differ: {differ})")


def main():
    t0 = time.monotonic()
    try:
        cmds = inputs()
        for name, args in cmds.items():
            for sig in (signal.SIGINT, signal.SIGTERM):
                signal_test(name, args, sig)
        signal_test("run", cmds["run"], signal.SIGTERM, keep_partial=True)
        signal_test("run", cmds["run"], signal.SIGINT, keep_partial=True)
        for sig in (signal.SIGHUP, signal.SIGQUIT, signal.SIGUSR1):  # every signal that ends a process
            signal_test("run", cmds["run"], sig)
        pipe_closed_test(cmds["run"])
        small = {
            "run": ["run", str(write(WORK / "small.toml", SCENARIO.format(length=20.0, type="continuous", foundation=CONTINUOUS, dt="2e-5", duration="0.02")))],
            "lab": ["lab", str(write(WORK / "lab_one.toml", LAB.format(frequencies=[5.0])))],
            "fit": cmds["fit"],
            "extract": ["extract", str(SRC / "scenarios/lab/example_histories/index.toml")],
            "campaign": ["campaign", str(SRC / "scenarios/diagnose/campaign_example.toml")],
        }
        for name, args in small.items():
            full_disk_test(name, args, 1024)
        for name in ("run", "lab"):
            not_a_directory_test(name, small[name])
        destroy_throws_test()
        rerun_test()
        stale_temporary_test(small["run"])
    finally:
        shutil.rmtree(WORK, ignore_errors=True)
    print(f"{len(FAILURES)} failure(s)" if FAILURES else "all fault checks passed", f"({time.monotonic() - t0:.1f} s)")
    return 1 if FAILURES else 0


if __name__ == "__main__":
    sys.exit(main())
