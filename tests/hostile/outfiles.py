#!/usr/bin/python3
"""Finding 3 of issue 14: output files are safe to write.

  (a) a symbolic link planted at the target (--vtu, --csv) is refused: exit
      2, one `FILE:0: ...` line, the link stays a link and the file it
      points to is untouched;
  (b) a FIFO (in place of a device such as /dev/null, which a test run as
      root must not risk) and a directory at the target: refused the same
      way, left as they were;
  (c) a link planted at the target while a study runs (after its
      temporaries are open): refused at the rename, exit 1, the link and
      its file untouched, no temporary left;
  (d) SIGTERM and SIGINT in the middle of a study: the process ends by the
      signal and leaves no temporary (`.tmp.`) file;
  (e) the temporaries have unpredictable names: two runs' names differ and
      are not `PATH.tmp.PID`.
usage: outfiles.py RECOIL
"""
import os
import re
import signal
import stat
import subprocess
import sys
import tempfile
import time

SCENE = """<scene>
  <material name="black" emissivity="0.9"/>
  <material name="shiny" diffuse="0.3" specular="0.4" phong="8"/>
  <spacecraft mass="250"/>
  <part name="emitter" material="black" sides="front" power="100">
    <rectangle size="1 1" divisions="4 4"/></part>
  <part name="mirror" material="shiny" rotate="1 0 0 170" translate="0 0.1 0.7">
    <rectangle size="1.2 1" divisions="4 4"/></part>
</scene>
"""
STUDY = """<study scene="scene.xml" mode="emission" samples="%d" seed="3" invalid="reject">
  <parameter name="kd" target="material:shiny/diffuse" distribution="uniform" min="0.1" max="0.5"/>
  <output name="acceleration_z_m_s2"/>
</study>
"""
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL: " + what)


def refused(p, path, want_status, what):
    lines = p.stderr.splitlines()
    check(p.returncode == want_status and len(lines) == 1 and
          lines[0].startswith(path + ":0: ") and p.stdout == "",
          "%s: exit %d (want %d), stdout %d bytes, stderr %r" %
          (what, p.returncode, want_status, len(p.stdout), p.stderr))


def temporaries(d):
    return [f for f in os.listdir(d) if ".tmp." in f]


def wait_for_temporary(d, proc, seconds=30):
    t0 = time.time()
    while time.time() - t0 < seconds and proc.poll() is None:
        if temporaries(d):
            return temporaries(d)
        time.sleep(0.01)
    return []


def main():
    recoil = os.path.abspath(sys.argv[1])
    with tempfile.TemporaryDirectory() as d:
        open(os.path.join(d, "scene.xml"), "w").write(SCENE)
        victim = os.path.join(d, "victim.txt")
        open(victim, "w").write("precious\n")
        scene = os.path.join(d, "scene.xml")

        # (a) a planted symbolic link
        for opt, cmd in (("--vtu", ["mesh", scene]), ("--vtu", ["solve", scene, "--mode",
                                                               "emission", "--rays", "16"])):
            link = os.path.join(d, "out.vtu")
            os.symlink(victim, link)
            p = subprocess.run([recoil] + cmd + [opt, link], capture_output=True, text=True,
                               timeout=120)
            refused(p, link, 2, "symlink at %s of %s" % (opt, cmd[0]))
            check("symbolic link" in p.stderr, "the message says symbolic link: %r" % p.stderr)
            check(os.path.islink(link) and os.readlink(link) == victim, "the link stays")
            check(open(victim).read() == "precious\n", "the linked file is untouched")
            os.unlink(link)
        # (b) a FIFO and a directory
        fifo = os.path.join(d, "fifo")
        os.mkfifo(fifo)
        p = subprocess.run([recoil, "mesh", scene, "--vtu", fifo], capture_output=True,
                           text=True, timeout=120)
        refused(p, fifo, 2, "FIFO as --vtu")
        check(stat.S_ISFIFO(os.lstat(fifo).st_mode), "the FIFO stays")
        sub = os.path.join(d, "sub")
        os.mkdir(sub)
        p = subprocess.run([recoil, "mesh", scene, "--vtu", sub], capture_output=True,
                           text=True, timeout=120)
        refused(p, sub, 2, "directory as --vtu")
        check(os.path.isdir(sub) and not os.listdir(sub), "the directory stays empty")
        check(not temporaries(d), "no temporary left: %s" % temporaries(d))

        # (c) a link planted while the study runs
        open(os.path.join(d, "study.xml"), "w").write(STUDY % 60000)
        csv = os.path.join(d, "out.csv")
        proc = subprocess.Popen([recoil, "study", "study.xml", "--rays", "64", "--csv", csv],
                                cwd=d, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        tmps = wait_for_temporary(d, proc)
        check(tmps, "a temporary appears while the study runs")
        os.symlink(victim, csv)
        out, errs = proc.communicate(timeout=300)
        p = subprocess.CompletedProcess(proc.args, proc.returncode, "", errs)
        refused(p, csv, 1, "link planted during the run")
        check(os.path.islink(csv) and open(victim).read() == "precious\n",
              "the planted link and its file untouched")
        check(not temporaries(d), "no temporary left after the refused rename: %s" %
              temporaries(d))
        os.unlink(csv)

        # (d) signals mid-write; (e) names
        open(os.path.join(d, "study.xml"), "w").write(STUDY % 2000000)
        names = []
        for sig in (signal.SIGTERM, signal.SIGINT):
            proc = subprocess.Popen([recoil, "study", "study.xml", "--rays", "64", "--csv", csv],
                                    cwd=d, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
            tmps = wait_for_temporary(d, proc)
            check(len(tmps) == 1, "one temporary while the study runs: %s" % tmps)
            names += tmps
            proc.send_signal(sig)
            proc.communicate(timeout=60)
            check(proc.returncode == -sig, "%s: ends by the signal (status %d)" %
                  (sig.name, proc.returncode))
            check(not temporaries(d) and not os.path.exists(csv),
                  "%s: no temporary and no output left: %s" % (sig.name, os.listdir(d)))
        check(len(set(names)) == 2, "two runs, two temporary names: %s" % names)
        check(all(not re.search(r"\.tmp\.\d+$", n) for n in names),
              "the names are not PATH.tmp.PID: %s" % names)
    print("output files: %d failures" % len(failures))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
