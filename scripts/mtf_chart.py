"""The MTF of Frame 4's transfer functions, from the `mtf` entry of `aeoss acquire`'s
acquire.json files: python3 scripts/mtf_chart.py OUT.png LABEL=acquire.json ...
(run with /usr/bin/python3, Debian's matplotlib)."""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

fig, axes = plt.subplots(1, 2, figsize=(12, 4.5))
for arg in sys.argv[2:]:
    label, path = arg.split("=", 1)
    m = json.load(open(path))["mtf"]
    for ax, axis, key in ((axes[0], "horizontal", "cycles_per_mrad_h"), (axes[1], "vertical", "cycles_per_mrad_v")):
        ax.plot(m[key], m[axis], label="%s (%dx%d; %.3f at Nyquist)" % (
            label, m["kernel"][0], m["kernel"][1], m["mtf_at_nyquist"][0 if axis == "horizontal" else 1]))
for ax, axis in zip(axes, ("horizontal", "vertical")):
    ax.set_xlabel("cycles per milliradian (Nyquist at the right end: 0.5 cycles per element)")
    ax.set_ylabel("MTF")
    ax.set_title("transfer function MTF, " + axis)
    ax.set_ylim(0, 1.05)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(sys.argv[1], dpi=100)
