#!/usr/bin/env python3
"""Run one libFuzzer harness of tests/fuzz for a bounded time (a meson test).

usage: run.py HARNESS NAME SOURCE_DIR BUILD_DIR

Runs HARNESS for $RECOIL_FUZZ_SECONDS seconds (default 60) with the
dictionary SOURCE_DIR/NAME.dict on three corpus folders: a working one
under BUILD_DIR/NAME-corpus (where libFuzzer writes the inputs it finds; it
is kept between runs and never committed), the seeds SOURCE_DIR/corpus/NAME
and the regression inputs SOURCE_DIR/crashes/NAME.  libFuzzer runs every
input of the three before it mutates, so a regression crashes at once.
Limits: -timeout (seconds per input, $RECOIL_FUZZ_TIMEOUT, default 10) and
-rss_limit_mb ($RECOIL_FUZZ_RSS_MB, default 2048; mallocs over it count as
crashes too).  Exit 0 when the run ends without a finding; otherwise the
harness's status, with the input that failed under BUILD_DIR/NAME-artifacts
and what to do with it.  Prints the executions per second.
"""
import os
import re
import subprocess
import sys


def main():
    harness, name, src, build = sys.argv[1:5]
    seconds = int(os.environ.get("RECOIL_FUZZ_SECONDS", "60"))
    timeout = int(os.environ.get("RECOIL_FUZZ_TIMEOUT", "10"))
    rss = int(os.environ.get("RECOIL_FUZZ_RSS_MB", "2048"))
    work = os.path.join(build, name + "-corpus")
    artifacts = os.path.join(build, name + "-artifacts")
    os.makedirs(work, exist_ok=True)
    os.makedirs(artifacts, exist_ok=True)
    dirs = [work]
    for d in (os.path.join(src, "corpus", name), os.path.join(src, "crashes", name)):
        if os.path.isdir(d):
            dirs.append(d)
    cmd = [harness, "-max_total_time=%d" % seconds, "-timeout=%d" % timeout,
           "-rss_limit_mb=%d" % rss, "-dict=" + os.path.join(src, name + ".dict"),
           "-artifact_prefix=" + artifacts + "/", "-print_final_stats=1"] + dirs
    print(" ".join(cmd), flush=True)
    env = dict(os.environ)
    env.setdefault("ASAN_OPTIONS", "detect_leaks=1:halt_on_error=1")
    env.setdefault("UBSAN_OPTIONS", "halt_on_error=1:print_stacktrace=1")
    p = subprocess.run(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                       universal_newlines=True, errors="replace")
    out = p.stdout
    stats = dict(re.findall(r"^stat::(\w+):\s+(\d+)", out, re.M))
    tail = out.splitlines()[-60:]
    if p.returncode != 0:
        print("\n".join(tail))
        found = [os.path.join(artifacts, f) for f in sorted(os.listdir(artifacts))]
        print("fuzz-%s: FAILED (status %d); inputs under %s: %s" %
              (name, p.returncode, artifacts, " ".join(found) or "none"))
        print("reproduce: %s FILE; keep the fixed input as tests/fuzz/crashes/%s/NAME" %
              (harness, name))
        return 1  # not 77, which libFuzzer uses for a crash and meson reads as a skip
    print("\n".join(l for l in tail if l.startswith(("#", "Done", "stat::"))))
    print("fuzz-%s: ok, %s runs in %d s, %s exec/s, corpus %d files" %
          (name, stats.get("number_of_executed_units", "?"), seconds,
           stats.get("average_exec_per_sec", "?"), len(os.listdir(work))))
    return 0


if __name__ == "__main__":
    sys.exit(main())
