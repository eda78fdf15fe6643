#!/usr/bin/python3
"""The equation labels of docs/theory.md against the citations of the tree.

usage: equations.py SOURCE_ROOT [--style-warn] [--fix-style [FILE...]]

Labels.  docs/theory.md numbers its equations at the right end of a line,
after a gap of two or more spaces: "(10h)", "(H15)", "(P1, P2)", "(U1–U3)"
(optionally followed by '.', ':' or ','). A label is a number with an
optional lower-case letter (1, 10h, 18a) or an upper-case section prefix
with a number and an optional letter (H15, T8b, R4).

Citations, in docs/*.md, README.md and every text file of src/, tests/,
bench/, validation/ and scripts/: the one style "Eq. X", "Eqs. X–Y" (a
range: every label defined between X and Y, in the order of theory.md),
"Eqs. X, Y and Z"; the older form of a prefixed label in parentheses,
"(H15)", "(T0)–(T5)", is read as a citation too but refused as the wrong
style (--fix-style rewrites it to "(Eq. H15)", "(Eqs. T0–T5)" in place, in the
FILEs given, relative to SOURCE_ROOT, or in every file scanned;
--style-warn prints those as warnings without failing).
"paper Eq. S_Lamb" names the seed paper's equations and is not ours.

Refused, one line each (FILE:LINE: what is wrong), exit status 1:
  - a label defined twice in docs/theory.md;
  - a citation of a label that docs/theory.md does not define;
  - a range whose ends are out of order;
  - a label that nothing cites, unless docs/theory.md lists it on its
    "Reference only:" line (equations stated for the reader, computed by
    no code);
  - a citation in the parenthesised style (outside theory.md's labels).
"""
import os
import re
import sys

LABEL = r"(?:[A-Z]?[0-9]+[a-z]?)"
DASH = r"\s*[-–]\s*"
# a label group at the right end of an equation line of theory.md
DEFINE = re.compile(r"(?:(?<=^    )\S.*?\s|\s{2,})\((" + LABEL + r"(?:(?:,\s*|" + DASH + r")" + LABEL + r")*)\)[.:,]?\s*$")
# "Eq. 10h", "Eqs. 13-18", "Eqs. 10k–10m, 18a", "Eq. 19 and 19b", "Eq. (12)"
CITE = re.compile(r"(?<![A-Za-z])(paper\s+)?Eqs?\.\s*\(?(" + LABEL + r"(?:(?:,\s*(?:and\s+)?|\s+and\s+|" + DASH + r")"
                  + LABEL + r"(?![\w/]))*)\)?")
# "(H15)", "(T0)-(T5)", "(H3)–(H6)"
PAREN = re.compile(r"(?<![\w])\(([A-Z][0-9]+[a-z]?)\)(?:" + DASH + r"\(([A-Z][0-9]+[a-z]?)\))?")
REFERENCE_ONLY = re.compile(r"^\s*Reference only:(.*)$")

TEXT_EXT = (".c", ".h", ".py", ".md", ".txt", ".xml", ".rng", ".build", ".sh", ".gp", "")
SCAN_DIRS = ["src", "tests", "bench", "validation", "scripts", "docs"]
SCAN_FILES = ["README.md"]
SKIP_DIRS = {"corpus", "__pycache__", ".git", "data"}


def split_group(text):
    """'13-18' -> [('13', '18')], '10k, 18a' -> [('10k', None), ('18a', None)]."""
    parts = []
    for piece in re.split(r",\s*(?:and\s+)?|\s+and\s+", text):
        m = re.fullmatch(r"(" + LABEL + r")(?:" + DASH + r"(" + LABEL + r"))?", piece.strip())
        if m:
            parts.append((m.group(1), m.group(2)))
    return parts


def read_labels(theory):
    """Defined labels in order, their lines, duplicates, the reference-only
    set and the line numbers that define labels."""
    order, where, problems, reference, define_lines = [], {}, [], set(), set()
    with open(theory, encoding="utf-8") as f:
        lines = f.read().split("\n")
    ranges = []
    for no, line in enumerate(lines, 1):
        m = DEFINE.search(line)
        if m and not line.lstrip().startswith(("-", "*")):
            define_lines.add(no)
            for a, b in split_group(m.group(1)):
                names = [a] if b is None else expand_numeric(a, b)
                for name in names:
                    if name in where:
                        problems.append("docs/theory.md:%d: (%s) defined twice (first at line %d)"
                                        % (no, name, where[name]))
                        continue
                    where[name] = no
                    order.append(name)
        r = REFERENCE_ONLY.match(line)
        if r:  # the paragraph, up to the next blank line
            ranges.append((no, r.group(1)))
            for k in range(no, len(lines)):
                if not lines[k].strip():
                    break
                ranges.append((k + 1, lines[k]))
    return order, where, problems, ranges, define_lines


def expand_numeric(a, b):
    """(U1–U3) defined at once: U1, U2, U3."""
    ma, mb = re.fullmatch(r"([A-Z]?)([0-9]+)", a), re.fullmatch(r"([A-Z]?)([0-9]+)", b)
    if ma and mb and ma.group(1) == mb.group(1) and int(ma.group(2)) <= int(mb.group(2)):
        return ["%s%d" % (ma.group(1), k) for k in range(int(ma.group(2)), int(mb.group(2)) + 1)]
    return [a, b]


def files(root):
    for d in SCAN_DIRS:
        for dirpath, dirnames, filenames in os.walk(os.path.join(root, d)):
            dirnames[:] = sorted(x for x in dirnames if x not in SKIP_DIRS)
            for fn in sorted(filenames):
                if fn.endswith(TEXT_EXT) or fn == "meson.build":
                    yield os.path.join(dirpath, fn)
    for fn in SCAN_FILES:
        p = os.path.join(root, fn)
        if os.path.isfile(p):
            yield p


def main(argv):
    root = argv[1]
    fix = "--fix-style" in argv
    warn = "--style-warn" in argv
    fix_only = set(argv[argv.index("--fix-style") + 1:]) if fix else set()
    warnings = []
    theory = os.path.join(root, "docs", "theory.md")
    order, where, problems, ref_lines, define_lines = read_labels(theory)
    index = {name: k for k, name in enumerate(order)}
    cited = set()
    reference = set()
    ref_line_nos = {no for no, _ in ref_lines}

    def family(name):
        """A bare number that only its lettered labels define (Eq. 10: 10a-10m)."""
        if re.fullmatch(r"[A-Z]?[0-9]+", name):
            return [x for x in order if re.fullmatch(re.escape(name) + r"[a-z]", x)]
        return []

    def resolve(rel, no, a, b, out):
        if a not in index and family(a):
            fa = family(a)
            if b is None:
                out.update(fa)
                return
            a = fa[0]
        if b is not None and b not in index and family(b):
            b = family(b)[-1]
        for name in (a,) if b is None else (a, b):
            if name not in index:
                problems.append("%s:%d: Eq. %s is not defined in docs/theory.md" % (rel, no, name))
                return
        if b is None:
            out.add(a)
        elif index[a] > index[b]:
            problems.append("%s:%d: Eqs. %s–%s: the range runs backwards in docs/theory.md"
                            % (rel, no, a, b))
        else:
            out.update(order[index[a]:index[b] + 1])

    for no, text in ref_lines:
        for m in CITE.finditer(text):
            for a, b in split_group(m.group(2)):
                resolve("docs/theory.md", no, a, b, reference)

    for path in files(root):
        rel = os.path.relpath(path, root).replace(os.sep, "/")
        if rel.startswith("tests/lint/equations"):
            continue
        try:
            with open(path, encoding="utf-8") as f:
                text = f.read()
        except (UnicodeDecodeError, OSError):
            continue
        lines = text.split("\n")
        changed = False
        fixing = fix and (not fix_only or rel in fix_only)
        for no, line in enumerate(lines, 1):
            if rel == "docs/theory.md" and no in ref_line_nos:
                continue
            body = line
            if rel == "docs/theory.md" and no in define_lines:
                body = DEFINE.sub("", line)
            for m in CITE.finditer(body):
                if m.group(1):
                    continue  # the seed paper's numbering
                for a, b in split_group(m.group(2)):
                    resolve(rel, no, a, b, cited)
            for m in PAREN.finditer(body):
                a, b = m.group(1), m.group(2)
                resolve(rel, no, a, b, cited)
                if not fixing:
                    (warnings if warn else problems).append("%s:%d: %s: cite as \"(%s)\" (one style; --fix-style rewrites it)"
                                    % (rel, no, m.group(0),
                                       "Eq. %s" % a if b is None else "Eqs. %s–%s" % (a, b)))
            if fixing and PAREN.search(body):
                def repl(m):
                    return "(Eq. %s)" % m.group(1) if m.group(2) is None else \
                        "(Eqs. %s–%s)" % (m.group(1), m.group(2))
                new = PAREN.sub(repl, body)
                if body != line:  # a defining line: keep its label
                    new = new + line[len(body):]
                if new != line:
                    lines[no - 1] = new
                    changed = True
        if changed:
            with open(path, "w", encoding="utf-8") as f:
                f.write("\n".join(lines))
            print("rewrote citations in %s" % rel)

    for name in order:
        if name not in cited and name not in reference:
            problems.append("docs/theory.md:%d: (%s) is cited nowhere (cite it, or list it on "
                            "the \"Reference only:\" line)" % (where[name], name))
    for name in sorted(cited & reference):
        problems.append("docs/theory.md:%d: (%s) is listed as reference only but cited"
                        % (where[name], name))
    for p in warnings:
        print("warning: " + p)
    for p in problems:
        print(p)
    if warnings:
        print("%d citations in the parenthesised style (warnings: run equations.py ROOT "
              "--fix-style to rewrite them)" % len(warnings))
    print("%d labels in docs/theory.md, %d cited, %d reference only: %d problem%s"
          % (len(order), len(cited), len(reference), len(problems), "" if len(problems) == 1 else "s"))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
