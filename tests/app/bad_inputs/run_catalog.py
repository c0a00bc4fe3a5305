#!/usr/bin/env python3
"""The bad-input catalog: every case of catalog.txt, run against `aeoss`.

A case is one line:  NAME | CODE | EDITS | ARGS | EXPECTED
- EDITS: `file: old => new`, several joined by ` ;; ` (or `-`), applied to a fresh copy
  of base/ (literal text; `\\n`, `\\t`, `\\0`, `\\|`, `\\xNN` (a raw byte) escapes; `old` `@end` appends).
  `file: @write => text` replaces the whole file.
- ARGS: the command line after `aeoss` (split like a shell); `render` and `sensor`
  get `--out OUT` added.
- EXPECTED: what must follow "aeoss: " on the one line of stderr (exactly); for exit
  code 2 (CLI11's own messages) only the first line is compared.
Each case must: exit with CODE, print exactly one line (code 2: at least one) on
stderr and nothing on stdout, create no output folder and leave the case folder as
it was. `--record` prints the catalog with EXPECTED replaced by what the binary says.
"""
import concurrent.futures
import os
import shlex
import shutil
import subprocess
import sys
import tempfile
import time

here = os.path.dirname(os.path.abspath(__file__))


def unescape(text):
    out, i = [], 0
    while i < len(text):
        if text[i:i + 2] == "\\x" and i + 4 <= len(text):
            out.append(chr(0xDC00 + int(text[i + 2:i + 4], 16)))  # a raw byte (surrogateescape)
            i += 4
        elif text[i] == "\\" and i + 1 < len(text):
            out.append({"n": "\n", "t": "\t", "0": "\0", "|": "|", "\\": "\\"}.get(text[i + 1], "\\" + text[i + 1]))
            i += 2
        else:
            out.append(text[i])
            i += 1
    return "".join(out)


def split_fields(line):
    fields, cur, i = [], [], 0
    while i < len(line):
        if line[i] == "\\" and i + 1 < len(line):
            cur.append(line[i:i + 2])
            i += 2
        elif line[i] == "|":
            fields.append("".join(cur).strip())
            cur = []
            i += 1
        else:
            cur.append(line[i])
            i += 1
    fields.append("".join(cur).strip())
    return fields


def listing(folder):
    return sorted(os.path.relpath(os.path.join(r, f), folder)
                  for r, _, files in os.walk(folder) for f in files)


def apply_edits(case, name, edits):
    """Applies a case's EDITS to the copy of base/ in `case`."""
    if edits == "-":
        return
    for edit in edits.split(" ;; "):
        file, _, rest = edit.partition(": ")
        old, _, new = rest.partition(" =>")
        new = new[1:] if new.startswith(" ") else new
        path = os.path.join(case, file.strip())
        new = unescape(new)
        if old == "@write":
            text = new
        else:
            with open(path, "rb") as f:
                text = f.read().decode("utf-8", "surrogateescape")
            if old == "@end":
                text += new
            else:
                old = unescape(old)
                if old not in text:
                    raise SystemExit(f"catalog error in {name}: {old!r} is not in {file}")
                text = text.replace(old, new, 1)
        with open(path, "wb") as f:
            f.write(text.encode("utf-8", "surrogateescape"))


def run_case(aeoss, scratch, name, edits, args):
    case = os.path.join(scratch, "case")
    shutil.copytree(os.path.join(here, "base"), case)
    apply_edits(case, name, edits)
    before = listing(case)
    argv = [aeoss] + shlex.split(args)
    out = os.path.join(scratch, "out")
    if argv[1] in ("render", "sensor"):
        argv += ["--out", out]
    p = subprocess.run(argv, cwd=case, capture_output=True, timeout=60)
    problems = []
    if os.path.exists(out):
        problems.append("an output folder was created")
        shutil.rmtree(out)
    if listing(case) != before:
        problems.append("files were written: " + ", ".join(sorted(set(listing(case)) - set(before))))
    return p, problems


def check(aeoss, scratch, index, fields, record):
    name, code, edits, args, expected = fields
    folder = os.path.join(scratch, str(index))
    started = time.monotonic()
    p, problems = run_case(aeoss, folder, name, edits, args)
    err = p.stderr.decode("utf-8", "replace")
    lines = err.splitlines()
    first = lines[0][len("aeoss: "):] if lines and lines[0].startswith("aeoss: ") else (lines[0] if lines else "")
    if record:
        return " | ".join([name, str(p.returncode), edits, args, first.replace("\\", "\\\\").replace("|", "\\|")])
    if p.returncode != int(code):
        problems.append(f"exit code {p.returncode}, expected {code}")
    if int(code) != 2 and len(lines) != 1:
        problems.append(f"{len(lines)} lines on stderr, expected one")
    if not lines or not lines[0].startswith("aeoss: ") and int(code) != 2:
        problems.append("stderr does not start with 'aeoss: '")
    if first != unescape(expected):
        problems.append(f"message:\n    got:      {first}\n    expected: {unescape(expected)}")
    if p.stdout:
        problems.append("printed on stdout")
    if time.monotonic() - started > 20:
        problems.append(f"took {time.monotonic() - started:.1f} s")
    return (f"FAIL {name}: " + "; ".join(problems)) if problems else f"ok   {name}"


def main():
    aeoss, record = os.path.abspath(sys.argv[1]), "--record" in sys.argv
    catalog = os.path.join(here, "catalog.txt")
    scratch = tempfile.mkdtemp(prefix="aeoss-catalog-")
    lines = open(catalog, encoding="utf-8").read().splitlines()
    cases = [(i, split_fields(line)) for i, line in enumerate(lines)
             if line.strip() and not line.startswith("#")]
    try:
        # Two at a time: each case is one short process, mostly start-up.
        with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
            results = dict(zip([i for i, _ in cases],
                               pool.map(lambda c: check(aeoss, scratch, c[0], c[1], record), cases)))
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    if record:
        for i, line in enumerate(lines):
            print(results.get(i, line))
        return
    failures = 0
    for i, _ in cases:
        print(results[i])
        failures += results[i].startswith("FAIL")
    print(f"{len(cases) - failures} of {len(cases)} bad inputs rejected as expected")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
