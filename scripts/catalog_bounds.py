#!/usr/bin/env python3
"""Sets the bounds in tests/cases/*/expected.toml from a run of the catalog test.

    python3 scripts/catalog_bounds.py build/tests/raycast/catalog_test [--check]

Runs the catalog test binary, reads the figures it prints for every case and mode, and
rewrites the number of each bound line already in an expected.toml (a line
`[expect.]NAME = { min = .., max = .. }` in [expect], [antialiased], [[simpler_priority]],
[flicker] or [unanchored]): which bounds a figure has (min, max or both) is the case's
choice, their values follow from the measurement by one rule, written into each line's
comment with the measured value:

- counts (elements, summed over the frames): max = the larger of 2x and +20 elements,
  min = the smaller of x/2 and -20 elements, at least 1 (a failure the case is built to
  show must show); a verdict count measured 0 (interior disagreement, its two parts,
  coplanar, and holes of the point-sampled comparison) keeps max = 0: the verdict itself;
- agreement (the lowest frame's): the disagreement d = 1 - agreement gets the count
  rule per frame, so min = 1 - max(2d, d + 20/P) and max = 1 - min(d/2, d - 20/P) with
  P the elements of a frame;
- fractions of elements (tone_outlier_fraction over all elements, blink fractions over
  the static elements): the count rule on the element count they stand for;
- tone levels (tone_rmse, tone_max, flicker means): max = 2x, min = x/2.

With --check nothing is written: exit 1 if any bound differs from what the rule gives.
"""
import math
import pathlib
import re
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
NUM = r"([-+0-9.eE]+|inf|nan)"
VIS = re.compile(
    r"^(?P<label>\S.*?)\s+(?:anti-aliased against \d+x\d+ rays: |unanchored: )?agreement " + NUM +
    r" edge (\d+) interior (\d+) \(scan-line wrong (\d+), ray casting wrong (\d+)\) coplanar (\d+)"
    r" holes scan (\d+) ray (\d+)(?:; tone RMSE " + NUM + r" max " + NUM + r" outliers " + NUM +
    r")? elements (\d+) frames (\d+)$")
FLICKER = re.compile(r"^(\S+)\s+flicker .* over (\d+) static elements \(.*?\):(.*)$")
VERDICT_COUNTS = {"interior_disagreement", "scan_line_wrong", "ray_casting_wrong", "coplanar",
                  "scan_line_holes", "ray_casting_holes"}
BOUND = re.compile(r"^(?P<key>(?:expect\.)?(?P<name>\w+)) = \{(?P<body>[^}]*)\}(?P<rest>.*)$")


def measure(binary):
    out = subprocess.run([binary], capture_output=True, text=True, check=False).stdout
    figures = {}  # (case, section) -> {name: (value, kind, scale)}
    for line in out.splitlines():
        m = VIS.match(line)
        if m:
            g = m.groups()
            label = g[0]
            case = label.split(" ")[0]
            if "anti-aliased against" in line:
                section = "antialiased"
            elif "unanchored:" in line:
                section = "unanchored"
            elif "(" in label:
                section = "simpler_priority " + label[label.index("("):]
            else:
                section = "expect"
            elements, frames = int(g[12]), int(g[13])
            f = {"agreement": (float(g[1]), "agreement", elements // frames)}
            for name, v in zip(["edge_disagreement", "interior_disagreement", "scan_line_wrong",
                                "ray_casting_wrong", "coplanar", "scan_line_holes",
                                "ray_casting_holes"], g[2:9]):
                f[name] = (int(v), "count", 1)
            if g[9] is not None:
                f["tone_rmse"] = (float(g[9]), "tone", 1)
                f["tone_max"] = (float(g[10]), "tone", 1)
                f["tone_outlier_fraction"] = (float(g[11]), "fraction", elements)
            figures[(case, section)] = f
            continue
        m = FLICKER.match(line)
        if m:
            case, static, rest = m.group(1), int(m.group(2)), m.group(3)
            f = {}
            for method, flicker, blink in re.findall(r" (\w+) " + NUM + " / " + NUM, rest):
                f[method + "_flicker"] = (float(flicker), "tone", 1)
                f[method + "_blink_fraction"] = (float(blink), "fraction", static)
            figures[(case, "flicker")] = f
    return figures


def fmt(v):
    if float(v).is_integer() and abs(v) < 1e15:
        return str(int(v))
    return f"{v:.6g}"


def bound(kind, value, scale, side, verdict_zero):
    """The bound `side` ('min' or 'max') of a figure measured as `value`."""
    if kind == "count" or kind == "fraction":
        n = value * scale  # elements
        if side == "max":
            if verdict_zero and n == 0:
                return 0, "the verdict: none"
            b = max(2 * n, n + 20)
            return (b if kind == "count" else b / scale), "max(2x, +20 elements)"
        b = max(1, min(math.floor(n / 2), n - 20))
        return (b if kind == "count" else b / scale), "min(x/2, -20 elements), at least 1"
    if kind == "agreement":
        d = (1 - value) * scale  # disagreeing elements in the lowest frame
        if side == "min":
            return math.floor((1 - max(2 * d, d + 20) / scale) * 1e6) / 1e6, \
                "disagreement max(2x, +20 elements per frame)"
        return math.ceil((1 - max(0, min(d / 2, d - 20)) / scale) * 1e6) / 1e6, \
            "disagreement min(x/2, -20 elements per frame)"
    if side == "max":
        return math.ceil(2 * value * 1e4) / 1e4, "2x"
    return math.floor(value / 2 * 1e4) / 1e4, "x/2"


def rewrite(path, case, figures):
    lines = path.read_text().splitlines()
    section, out, changed = None, [], False
    tree, depth = True, False
    for line in lines:
        h = re.match(r"^\[\[?(\w+)\]\]?", line)
        if h:
            section = h.group(1)
            tree, depth = True, False
        if section == "simpler_priority":
            b = re.match(r"^(priority_tree|resolve_depth) = (true|false)", line)
            if b and b.group(1) == "priority_tree":
                tree = b.group(2) == "true"
            elif b:
                depth = b.group(2) == "true"
        m = BOUND.match(line)
        key = (case, section)
        if section == "simpler_priority":
            key = (case, "simpler_priority " + ("(tree" if tree else "(centroids")
                   + (", depth)" if depth else ", no depth)"))
        if m and section in ("expect", "antialiased", "simpler_priority", "flicker", "unanchored") \
                and key in figures and m.group("name") in figures[key]:
            name = m.group("name")
            value, kind, scale = figures[key][name]
            sides = re.findall(r"(min|max)\s*=", m.group("body"))
            verdict_zero = name in VERDICT_COUNTS and not (
                section == "antialiased" and name.endswith("_holes"))
            parts, why = [], []
            for side in ("min", "max"):
                if side in sides:
                    b, reason = bound(kind, value, scale, side, verdict_zero)
                    parts.append(f"{side} = {fmt(b)}")
                    why.append(f"{side}: {reason}")
            new = f"{m.group('key')} = {{ {', '.join(parts)} }}  # measured {fmt(value)}; " + \
                "; ".join(why)
            changed |= new != line
            line = new
        out.append(line)
    return "\n".join(out) + "\n", changed


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    figures = measure(sys.argv[1])
    check = "--check" in sys.argv[2:]
    stale = []
    for path in sorted((ROOT / "tests/cases").glob("*/expected.toml")):
        text, changed = rewrite(path, path.parent.name, figures)
        if changed:
            stale.append(path)
            if not check:
                path.write_text(text)
    for p in stale:
        print(("stale: " if check else "updated: ") + str(p.relative_to(ROOT)))
    if check and stale:
        sys.exit(1)


if __name__ == "__main__":
    main()
