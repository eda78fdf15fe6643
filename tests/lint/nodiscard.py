#!/usr/bin/python3
"""Every function of src/**/*.h that returns rc_status is RC_NODISCARD.

usage: nodiscard.py SOURCE_ROOT [--fix]

A declaration is a line of a header that starts (after `static inline`,
if any) with `rc_status rc_NAME(`; it must carry RC_NODISCARD (defined in
src/core/rc_error.h: __attribute__((warn_unused_result))) at its start.
Excepted: rc_error_set (and rc_error_set_at behind it), whose returned status is a convenience (it records
the error; RC_FAIL and the readers call it as a statement).  Without
--fix: one line FILE:LINE: NAME lacks RC_NODISCARD for each, exit status 1.
With --fix: the attribute is added in place (then run clang-format -i on
the files it names), exit status 0.  Rerun it after adding headers.
"""
import os
import re
import sys

EXCEPT = {"rc_error_set", "rc_error_set_at"}
DECL = re.compile(r"^(static inline )?rc_status (rc_\w+)\(")


def main(argv):
    root, fix = argv[1], "--fix" in argv
    missing = []
    for dirpath, dirnames, filenames in os.walk(os.path.join(root, "src")):
        dirnames.sort()
        for fn in sorted(filenames):
            if not fn.endswith(".h"):
                continue
            path = os.path.join(dirpath, fn)
            rel = os.path.relpath(path, root).replace(os.sep, "/")
            with open(path, encoding="utf-8") as f:
                lines = f.read().split("\n")
            changed = False
            for no, line in enumerate(lines, 1):
                m = DECL.match(line)
                if m and m.group(2) not in EXCEPT:
                    if fix:
                        lines[no - 1] = "RC_NODISCARD " + line
                        changed = True
                    else:
                        missing.append("%s:%d: %s lacks RC_NODISCARD" % (rel, no, m.group(2)))
            if changed:
                with open(path, "w", encoding="utf-8") as f:
                    f.write("\n".join(lines))
                print(rel)
    for p in missing:
        print(p)
    if missing:
        print("%d declarations lack RC_NODISCARD (tests/lint/nodiscard.py ROOT --fix)"
              % len(missing))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
