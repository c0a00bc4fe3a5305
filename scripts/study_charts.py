"""Charts and docs/performance.md from the speed-against-accuracy study's results.json.

    /usr/bin/python3 scripts/study_charts.py --results out/study/results.json \
        --charts docs/performance --doc docs/performance.md [--check]

Debian's python3-matplotlib (hence /usr/bin/python3, not whatever python3 is on PATH).
Every chart has labelled axes with units, and the machine and date of the run in its
footer. --check fails (exit 1) if a chart or a section of the page is missing.
"""
import argparse
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

DPI = 80


def footer(fig, r):
    m = r["machine"]
    fig.text(0.01, 0.01, f"{m['cpu']}, {m['cores']} cores · {r['date']} · medians of {r['repetitions']}",
             fontsize=7, color="0.35")


def log_log(ax, xlabel, title):
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("time per frame (ms, log scale)")
    ax.set_title(title)
    ax.legend(fontsize=7)
    ax.grid(True, which="both", alpha=0.3)


def save(fig, r, charts, name):
    footer(fig, r)
    fig.tight_layout(rect=(0, 0.04, 1, 1))
    path = os.path.join(charts, name)
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def fit_slope(xs, ys):
    """Least-squares slope of log y against log x."""
    lx = [math.log(x) for x in xs]
    ly = [math.log(y) for y in ys]
    n = len(lx)
    mx, my = sum(lx) / n, sum(ly) / n
    sxx = sum((a - mx) ** 2 for a in lx)
    if sxx == 0:
        return float("nan")
    return sum((a - mx) * (b - my) for a, b in zip(lx, ly)) / sxx


def visibility_chart(r, charts):
    frames = r["visibility"]
    fig, ax = plt.subplots(figsize=(7, 4.5))
    markers = {"scan-line": "o", "Embree": "s"}
    names = [v["name"] for v in frames[0]["variants"]]
    for i, name in enumerate(names):
        xs = [f["variants"][i]["ms"] for f in frames]
        ys = [f["variants"][i]["error"]["rmse"] for f in frames]
        fam = frames[0]["variants"][i]["family"]
        ax.scatter(xs, ys, marker=markers.get(fam, "x"), label=name, s=36)
    ax.set_xscale("log")
    ax.set_xlabel("time per frame, one thread (ms, log scale)")
    n = math.isqrt(frames[0]["reference_rays_per_element"])
    ax.set_ylabel(f"tone RMSE against {n}×{n}-ray reference (0–255 scale)")
    f0 = frames[0]
    ax.set_title(f"Visibility and edges: {len(frames)} frames at {f0['width']}×{f0['height']}")
    ax.legend(fontsize=8)
    ax.grid(True, which="both", alpha=0.3)
    return save(fig, r, charts, "visibility.png")


def transfer_chart(r, charts):
    t = r["transfer"]
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4.5))
    vs = t["variants"]
    names = [v["name"] for v in vs]
    colours = {"aeoss": "tab:blue", "OpenCV": "tab:orange", "OpenImageIO": "tab:green"}
    a1.barh(names, [v["ms"] for v in vs], color=[colours[v["family"]] for v in vs])
    a1.set_xscale("log")
    a1.set_xlabel("filter time per frame, one thread (ms, log scale)")
    a1.set_title(f"Transfer function time, {t['width']}×{t['height']}")
    a1.invert_yaxis()
    a1.tick_params(axis="y", labelsize=8)
    own = [v for v in vs if "versus_seed_5x5" in v and v["name"] != "seed 5x5 weights"]
    floor = 0.01  # log axis: identical images (RMSE 0) are drawn at the floor
    a2.scatter([v["ms"] for v in own], [max(v["versus_seed_5x5"]["rmse"], floor) for v in own],
               label="with the fly-in's noise")
    a2.scatter([v["ms"] for v in own], [max(v["versus_seed_5x5_noise_free"]["rmse"], floor) for v in own],
               marker="x", label="noise-free")
    for v in own:
        a2.annotate(v["name"].replace(" separable", " sep.").replace(" direct", " dir."),
                    (v["ms"], max(v["versus_seed_5x5_noise_free"]["rmse"], floor)), fontsize=6,
                    xytext=(3, -8), textcoords="offset points")
    y = t["noise_yardstick"]["rmse"]
    a2.axhline(y, color="red", linestyle="--", linewidth=1, label="two noise draws of one frame")
    a2.set_xscale("log")
    a2.set_yscale("log")
    a2.set_xlabel("filter time per frame, one thread (ms, log scale)")
    a2.set_ylabel("display RMSE against the seed's 5×5\n(0–255 scale, log)")
    a2.set_title("Discernibility (whole Frame 4 output)")
    a2.legend(fontsize=7)
    a2.grid(True, which="both", alpha=0.3)
    return save(fig, r, charts, "transfer.png")


def culling_chart(r, charts):
    c = r["culling"]
    frames = [f["frame"] for f in c["frames"]]
    fig, axes = plt.subplots(3, 1, figsize=(7, 8), sharex=True)
    for i, t in enumerate(c["thresholds_px"]):
        rows = [f["variants"][i] for f in c["frames"]]
        label = f"threshold {t:g} px"
        axes[0].plot(frames, [v["faces_kept"] for v in rows], label=label)
        axes[1].plot(frames, [v["ms"] for v in rows], label=label)
        axes[2].plot(frames, [v["rmse_after_transfer"] for v in rows], label=label)
    axes[0].set_ylabel("faces kept")
    axes[1].set_ylabel("Frames 2+3 time (ms)")
    axes[2].set_ylabel("RMSE vs full model\nafter 5×5 transfer (0–255)")
    axes[2].set_xlabel("frame of the fly-in (range closes from 6 km to 1.2 km)")
    axes[0].set_title(f"Projected-size culling over the fly-in, {c['width']}×{c['height']}")
    axes[0].legend(fontsize=7, ncol=2)
    for a in axes:
        a.grid(True, alpha=0.3)
    return save(fig, r, charts, "culling.png")


def detail_chart(r, charts):
    cv = r["curvature"]["variants"]
    fg = r["fog"]["frames"]
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4.2))
    for curv, label in ((True, "vertex normals (curvature)"), (False, "flat facets")):
        rows = [v for v in cv if v["curvature"] == curv]
        a1.plot([v["faces"] for v in rows], [v["error"]["rmse"] for v in rows], marker="o", label=label)
    a1.set_xscale("log")
    a1.set_xlabel("faces in the tank model (log scale)")
    a1.set_ylabel("tone RMSE vs 256 smooth facets (0–255)")
    a1.set_title("Curvature against facets: one storage tank")
    a1.legend(fontsize=8)
    a1.grid(True, which="both", alpha=0.3)
    xs = [f["frame"] for f in fg]
    a2.plot(xs, [f["exact_ms"] for f in fg], marker="o", label="exact per element (ms)")
    a2.plot(xs, [f["per_span_linear_ms"] for f in fg], marker="s", label="per-span linear (ms)")
    a2.set_xlabel("frame of the fly-in")
    a2.set_ylabel("Frames 2+3 time (ms)")
    a3 = a2.twinx()
    a3.plot(xs, [f["error"]["max_difference"] for f in fg], color="red", linestyle="--", label="max difference")
    a3.set_ylabel("largest tone difference, linear vs exact (0–255)", color="red")
    a2.set_title("Fog: exact against per-span linear")
    a2.legend(fontsize=8, loc="upper left")
    a2.grid(True, alpha=0.3)
    return save(fig, r, charts, "detail.png")


# The one-thread series of the scaling section, like with like: point-sampled visibility
# against one ray per element, anti-aliased tones against 4×4 rays with tones.
LIKE_WITH_LIKE = [
    ("point_visibility_ms_1_thread", "scan-line point-sampled visibility, 1 thread", "-."),
    ("embree_ms_1_thread", "Embree 1 ray, cross-check caster, 1 thread", ":"),
    ("embree_plain_ms_1_thread", "Embree 1 ray, plain packets, 1 thread", ":"),
    ("embree_4x4_tone_ms_1_thread", "Embree 4×4 rays with tones, 1 thread", "--"),
]


def scaling_chart(r, charts):
    s = r["scaling"]
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4.5))
    slopes = {}
    for th in s["threads"]:
        key = f"scan_ms_{th}_threads"
        xs = [f["faces"] for f in s["faces"]]
        ys = [f[key] for f in s["faces"]]
        k = fit_slope(xs, ys)
        slopes[f"faces_{th}"] = k
        a1.plot(xs, ys, marker="o", label=f"scan-line, {th} thread{'s' if th > 1 else ''} (slope {k:.2f})")
    xs = [f["faces"] for f in s["faces"]]
    for key, label, style in LIKE_WITH_LIKE:
        if key not in s["faces"][0]:
            continue
        ys = [f[key] for f in s["faces"]]
        k = fit_slope(xs, ys)
        slopes["faces_" + key] = k
        a1.plot(xs, ys, marker="s", linestyle=style, label=f"{label} (slope {k:.2f})")
    log_log(a1, "faces in the generated city (log scale)",
            f"Against faces, {s['faces'][0]['width']}×{s['faces'][0]['height']}")
    for th in s["threads"]:
        key = f"frame_ms_{th}_threads"
        xs = [p["pixels"] for p in s["pixels"]]
        ys = [p[key] for p in s["pixels"]]
        k = fit_slope(xs, ys)
        slopes[f"pixels_{th}"] = k
        a2.plot(xs, ys, marker="o", label=f"whole pipeline, {th} thread{'s' if th > 1 else ''} (slope {k:.2f})")
    log_log(a2, "pixels per frame (log scale)", "Against pixels: fly-in middle frame")
    return save(fig, r, charts, "scaling.png"), slopes


def terrain_chart(r, charts):
    t = r["terrain"]
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4.5))
    slopes = {}
    xs = [z["cells"] for z in t["sizes"]]
    for key, label, style in (("frames23_ms", "Frames 2+3, anti-aliased, levels", "-"),
                              ("frames23_point_ms", "Frames 2+3, point sampled, levels", "-"),
                              ("frame_terrain_ms", "the frame's terrain (selection and faces)", ":"),
                              ("embree_plain_ms", "plain Embree, 16-ray packets, levels", "--")):
        ys = [z[key] for z in t["sizes"]]
        k = fit_slope(xs, ys)
        slopes["terrain_" + key] = k
        a1.plot(xs, ys, marker="o", linestyle=style, label=f"{label} (slope {k:.2f})")
    full = [z for z in t["sizes"] if "full_grid_frames23_ms" in z]
    if full:
        a1.plot([z["cells"] for z in full], [z["full_grid_frames23_ms"] for z in full], marker="x",
                linestyle="-.", label="Frames 2+3, anti-aliased, every cell")
    log_log(a1, "grid cells (10 m spacing, log scale)",
            f"Terrain levels against grid size, {t['width']}×{t['height']}, error_px 0.5")
    sw = t["sweep"]
    a2.plot([v["frames23_ms"] for v in sw], [v["rmse_worst"] for v in sw], marker="o",
            label="worst tone RMSE against every cell")
    a2.plot([v["frames23_ms"] for v in sw], [v["pop_rmse_worst"] for v in sw], marker="s",
            linestyle="--", label="worst pop (RMSE, same view, previous blocks)")
    for v in sw:
        a2.annotate(f"{v['error_px']:g} px", (v["frames23_ms"], v["rmse_worst"]), fontsize=7,
                    textcoords="offset points", xytext=(4, 4))
    a2.set_xlabel("Frames 2+3, anti-aliased (ms per frame)")
    a2.set_ylabel("tone RMSE (0–255)")
    a2.set_title(f"error_px swept: {t['sweep_cells']} cells, {t['pass_frames']} frames")
    a2.legend(fontsize=7)
    a2.grid(True, alpha=0.3)
    return save(fig, r, charts, "terrain.png"), slopes


def culling_note(c):
    kept = [sum(f["variants"][i]["faces_kept"] for f in c["frames"]) for i in range(len(c["thresholds_px"]))]
    first = next((th for th, k in zip(c["thresholds_px"], kept) if k < kept[0]), None)
    if first is None:
        return (f"On the shipped fly-in at {c['width']}×{c['height']} the culling threshold drops no face at any "
                "threshold tried (table 3).")
    ms = [sum(f["variants"][i]["ms"] for f in c["frames"]) for i in range(len(c["thresholds_px"]))]
    return (f"On the shipped fly-in at {c['width']}×{c['height']} the culling threshold first drops faces at "
            f"{first:g} projected pixels; at {c['thresholds_px'][-1]:g} px it keeps {kept[-1] / kept[0] * 100:.1f} % "
            f"of the faces for {ms[-1] / ms[0] * 100:.0f} % of the Frames 2+3 time (table 3).")


def fmt_ms(x):
    return f"{x:.1f}" if x >= 1 else f"{x:.2f}"


def ratio_words(a, b):
    """How a compares with b, phrased from their ratio."""
    q = a / b if b else math.inf
    if q >= 1.1:
        return f"{q:.1f}× the time of"
    if q <= 1 / 1.1:
        return f"{1 / q:.1f}× faster than"
    return f"within 10 % of"


def machine_sentence(r):
    """What else ran on the machine, from the load averages recorded per section."""
    load = r.get("load") or {}
    cores = r["machine"]["cores"]
    samples = [(name, when, v[when][0]) for name, v in load.items() for when in ("before", "after") if v.get(when)]
    if not samples:
        return "No load averages were recorded in this run. "
    lo = min(samples, key=lambda x: x[2])
    hi = max(samples, key=lambda x: x[2])
    text = (f"The 1-minute load average, read before and after each section, ranged from {lo[2]:.2f} "
            f"({lo[1]} {lo[0]}) to {hi[2]:.2f} ({hi[1]} {hi[0]}) on {cores} cores")
    if hi[2] > 1.0:
        text += (f", up to {hi[2] - 1.0:.2f} above the study's own one thread: other work shared the machine, "
                 "so absolute times carry that load; ratios within a section were measured back to back. ")
    else:
        text += ": the study's thread had the machine nearly to itself. "
    return text


def findings(r):
    """The three most important findings, each a claim with the premise the data must meet.
    Returns (title, text, premise_holds, premise)."""
    out = []
    vis = r["visibility"]
    n_ref = math.isqrt(vis[0]["reference_rays_per_element"])
    names = [v["name"] for v in vis[0]["variants"]]
    mean = {n: (sum(f["variants"][i]["ms"] for f in vis) / len(vis),
                sum(f["variants"][i]["error"]["rmse"] for f in vis) / len(vis)) for i, n in enumerate(names)}
    aa_name = "scan-line anti-aliased"
    aa = mean[aa_name]
    others = {n: v for n, v in mean.items() if n != aa_name}
    dominating = [n for n, (ms, e) in others.items() if ms <= aa[0] and e <= aa[1]]
    more_accurate = {n: v for n, v in others.items() if v[1] < aa[1]}
    faster = {n: v for n, v in others.items() if v[0] < aa[0]}
    premise = ("no variant is both as fast and as accurate; every more accurate variant takes at least 2× its "
               "time; every faster variant has at least 2× its error")
    holds = (not dominating and all(v[0] >= 2 * aa[0] for v in more_accurate.values())
             and all(v[1] >= 2 * aa[1] for v in faster.values()))
    parts = [f"Against the {n_ref}×{n_ref}-ray reference (mean over {len(vis)} frames) the anti-aliased scan-line "
             f"renderer has a tone RMSE of {aa[1]:.2f} in {fmt_ms(aa[0])} ms per frame."]
    for n, (ms, e) in sorted(more_accurate.items(), key=lambda x: x[1][0]):
        parts.append(f"More accurate: {n}, {e:.2f} in {fmt_ms(ms)} ms ({ms / aa[0]:.1f}× the time).")
    for n, (ms, e) in sorted(faster.items(), key=lambda x: x[1][0]):
        parts.append(f"Faster: {n}, {e:.2f} in {fmt_ms(ms)} ms ({e / aa[1]:.1f}× the error).")
    for n in dominating:
        parts.append(f"{n} is both at least as fast and at least as accurate.")
    rest = [n for n in others if n not in more_accurate and n not in faster and n not in dominating]
    for n in rest:
        ms, e = others[n]
        parts.append(f"{n}: {e:.2f} in {fmt_ms(ms)} ms (slower and less accurate).")
    out.append(("Anti-aliased scan-line is the best trade for edges", " ".join(parts), holds, premise))

    t = r["transfer"]
    tv = {v["name"]: v for v in t["variants"]}
    uni = tv["uniform 5x5 separable"]
    ys = t["noise_yardstick"]["rmse"]
    d = uni["versus_gaussian"]["rmse"]
    agree = d < ys / 10
    filters = {n: v["ms"] for n, v in tv.items() if "5x5" in n}
    fast = min(filters, key=filters.get)
    slow = max(filters, key=filters.get)
    spread = filters[slow] / filters[fast] if filters[fast] else math.inf
    cost = (f"The {len(filters)} 5×5 filters cost within {spread:.1f}× of each other "
            f"({fmt_ms(filters[fast])} to {fmt_ms(filters[slow])} ms)" if spread <= 1.5 else
            f"The {len(filters)} 5×5 filters differ in cost by {spread:.0f}×: {fast} {fmt_ms(filters[fast])} ms "
            f"to {slow} {fmt_ms(filters[slow])} ms")
    cost += "; " + ", ".join(f"{n} {fmt_ms(ms)} ms" for n, ms in sorted(filters.items(), key=lambda x: x[1])) + "."
    out.append(("Uniform and Gaussian 5×5 transfer functions are indistinguishable through Frame 4, as the seed "
                "found",
                f"Through the whole of Frame 4 (the fly-in's sensor, the same noise draw) uniform 5×5 differs from the "
                f"Gaussian 5×5 by an RMSE of {d:.2f} tone levels (noise-free "
                f"{uni['versus_gaussian_noise_free']['rmse']:.2f}, SSIM {uni['versus_gaussian_noise_free']['ssim']:.4f}); "
                f"two noise draws of the same frame differ by {ys:.2f}, "
                f"{ys / max(d, 1e-9):.1f}× as much. " + cost,
                agree, "the uniform-against-Gaussian RMSE below a tenth of the noise yardstick (two noise draws)"))

    sf = r["scaling"]["faces"]
    xs = [f["faces"] for f in sf]
    big = sf[-1]
    series = {k: fit_slope(xs, [f[k] for f in sf]) for k, _, _ in LIKE_WITH_LIKE if k in sf[0]}
    k_aa = fit_slope(xs, [f["scan_ms_1_threads"] for f in sf])
    have = all(k in sf[0] for k, _, _ in LIKE_WITH_LIKE) and len(sf) >= 2
    if have:
        pv, e1, ep, e16 = (big[k] for k, _, _ in LIKE_WITH_LIKE)
        aa_ms = big["scan_ms_1_threads"]
        plain_cross = next((f["faces"] for f in sf if f["embree_plain_ms_1_thread"] < f["point_visibility_ms_1_thread"]), None)
        text = (f"On the generated city at {big['width']}×{big['height']}, one thread, like with like. Visibility "
                f"alone: the scan-line's point-sampled face and depth images grow as faces^{series['point_visibility_ms_1_thread']:.2f}, "
                f"one Embree ray per element as faces^{series['embree_ms_1_thread']:.2f} (cross-check caster) and "
                f"faces^{series['embree_plain_ms_1_thread']:.2f} (plain packets); at {big['faces']} faces they take "
                f"{fmt_ms(pv)}, {fmt_ms(e1)} and {fmt_ms(ep)} ms: the scan-line is {ratio_words(pv, ep)} plain Embree"
                + (f", which is the faster from {plain_cross} faces up" if plain_cross else
                   ", at every city size measured" if pv < ep else "") + ". "
                f"Anti-aliased tones: the scan-line grows as faces^{k_aa:.2f} ({fmt_ms(aa_ms)} ms at {big['faces']} faces), "
                f"Embree at 4×4 rays with tones as faces^{series['embree_4x4_tone_ms_1_thread']:.2f} ({fmt_ms(e16)} ms): "
                f"the scan-line is {ratio_words(aa_ms, e16)} it. " + culling_note(r["culling"]))
        holds = (series["point_visibility_ms_1_thread"] > series["embree_plain_ms_1_thread"]
                 and k_aa > series["embree_4x4_tone_ms_1_thread"])
        out.append(("Scan-line time grows faster with the faces than Embree's, like with like", text, holds,
                    "the fitted slope of point-sampled visibility above plain Embree's one ray per element, and "
                    "that of anti-aliased tones above Embree's 4×4 rays with tones"))
    else:
        out.append(("Scaling against faces", "This run lacks the like-with-like series of the scaling section.",
                    False, "the one-thread visibility and tone series over at least two city sizes"))
    return out


def page(r, charts_rel, slopes):
    m = r["machine"]
    L = []
    L.append("# Speed against accuracy\n")
    L.append("Generated by `bash scripts/study.sh` (the driver `bench/study.cpp`, the charts "
             "`scripts/study_charts.py`, the data `docs/performance/results.json`); do not edit by hand. Every "
             f"figure below was measured in one run on one machine: **{m['cpu']}, {m['cores']} cores, {r['date']}**; "
             f"times are medians of {r['repetitions']} repetitions, milliseconds per frame on one thread unless "
             "stated. " + machine_sentence(r) + "\n")

    # Findings first: computed from the data, each printed only where its premise holds.
    vis = r["visibility"]
    t = r["transfer"]
    ys = t["noise_yardstick"]["rmse"]
    c = r["culling"]
    cv = r["curvature"]["variants"]
    L.append("## The three most important findings\n")
    for i, (title, text, holds, premise) in enumerate(findings(r), 1):
        if holds:
            L.append(f"{i}. **{title}.** {text}")
        else:
            L.append(f"{i}. **Not supported by this run: {title}.** Premise not met: {premise}. {text}")
    L.append("")

    L.append("## 1. Visibility and edges\n")
    L.append(f"![visibility]({charts_rel}/visibility.png)\n")
    L.append("Error: tone RMSE (0–255) of the pre-sensor tone image against Embree at "
             f"{vis[0]['reference_rays_per_element']} rays per element (the mean of the sub-samples' fogged face "
             "tones); curvature off so both shade faces alike. `>8` is the share of pixels off by more than 8 "
             "tone levels.\n")
    L.append("| frame | variant | ms | RMSE | PSNR dB | >8 |")
    L.append("|---|---|---:|---:|---:|---:|")
    for f in vis:
        for v in f["variants"]:
            e = v["error"]
            L.append(f"| {f['sequence']} {f['frame']} | {v['name']} | {fmt_ms(v['ms'])} | {e['rmse']:.2f} | "
                     f"{e['psnr'] if e['psnr'] is None else round(e['psnr'], 1)} | {e['share_over_threshold']:.4f} |")
    L.append("")

    L.append("## 2. Transfer function\n")
    L.append(f"![transfer]({charts_rel}/transfer.png)\n")
    L.append(f"On the fly-in's frame {t['frame']} at {t['width']}×{t['height']} (element "
             f"{t['element_arcmin'][0]:.3f}′). Time: the filter alone on one thread. Discernibility: whole Frame 4 "
             f"(FLIR preset, {t['noise_percent']:g} % noise, the same noise draw) with each transfer function, against "
             f"the seed's 5×5 and the Gaussian; the yardstick is two noise draws of the seed's 5×5 frame: RMSE "
             f"{ys:.2f}, SSIM {t['noise_yardstick']['ssim']:.4f}. Peers (OpenCV, OpenImageIO) compute the same "
             "image as Frame 4's filter (largest difference in the last column).\n")
    L.append("| variant | kernel | ms | RMSE vs seed 5×5 | noise-free | RMSE vs Gaussian | noise-free SSIM vs Gaussian | max diff from Frame 4 filter |")
    L.append("|---|---|---:|---:|---:|---:|---:|---:|")
    for v in t["variants"]:
        if "versus_seed_5x5" in v:
            L.append(f"| {v['name']} | {v['kernel']} | {fmt_ms(v['ms'])} | {v['versus_seed_5x5']['rmse']:.2f} | "
                     f"{v['versus_seed_5x5_noise_free']['rmse']:.2f} | {v['versus_gaussian']['rmse']:.2f} | "
                     f"{v['versus_gaussian_noise_free']['ssim']:.4f} | {v['difference_from_frame4_filter']:.1e} |")
        else:
            L.append(f"| {v['name']} | {v['kernel']} | {fmt_ms(v['ms'])} | | | | | {v['difference_from_frame4_filter']:.1e} |")
    L.append("")

    L.append("## 3. Model detail: culling by projected size\n")
    L.append(f"![culling]({charts_rel}/culling.png)\n")
    L.append("Objects whose bounding sphere projects smaller than the threshold are dropped. Error: tone RMSE "
             "against the full model (threshold 0), before and after the seed's 5×5 transfer function; "
             "figures summed (faces, time) or worst (error) over the sampled frames.\n")
    L.append("| threshold px | faces kept (sum) | Frames 2+3 ms (sum) | worst RMSE | worst RMSE after transfer | largest frame-to-frame change |")
    L.append("|---:|---:|---:|---:|---:|---:|")
    for i, th in enumerate(c["thresholds_px"]):
        rows = [f["variants"][i] for f in c["frames"]]
        jumps = [abs(b["rmse_after_transfer"] - a["rmse_after_transfer"]) for a, b in zip(rows, rows[1:])]
        L.append(f"| {th:g} | {sum(v['faces_kept'] for v in rows)} | {sum(v['ms'] for v in rows):.0f} | "
                 f"{max(v['rmse'] for v in rows):.2f} | {max(v['rmse_after_transfer'] for v in rows):.2f} | "
                 f"{max(jumps) if jumps else 0:.2f} |")
    L.append("")

    idx = c["thresholds_px"].index(1.25) if 1.25 in c["thresholds_px"] else 0
    L.append(f"The default threshold is {c['thresholds_px'][idx]:g} px (a quarter of the 5-element transfer "
             "function). " + culling_note(c) + " The largest frame-to-frame change of the error (the size of a pop "
             "as detail arrives) is in the last column.\n")
    L.append("## 4. Fog and curvature\n")
    L.append(f"![detail]({charts_rel}/detail.png)\n")
    L.append("| fog: frame | half distance m | exact ms | per-span linear ms | RMSE | max difference |")
    L.append("|---:|---:|---:|---:|---:|---:|")
    for f in r["fog"]["frames"]:
        L.append(f"| {f['frame']} | {f['half_distance_m']:.0f} | {fmt_ms(f['exact_ms'])} | "
                 f"{fmt_ms(f['per_span_linear_ms'])} | {f['error']['rmse']:.4f} | {f['error']['max_difference']:.3f} |")
    L.append("")
    L.append("A storage tank (30 m × 14 m) seen from 130 m, against 256 facets with vertex normals:\n")
    L.append("| facets | faces | curvature | ms | RMSE | >8 |")
    L.append("|---:|---:|---|---:|---:|---:|")
    for v in cv:
        L.append(f"| {v['facets']} | {v['faces']} | {'vertex normals' if v['curvature'] else 'flat'} | "
                 f"{fmt_ms(v['ms'])} | {v['error']['rmse']:.2f} | {v['error']['share_over_threshold']:.4f} |")
    flat = [v for v in cv if not v["curvature"]]
    smooth = [v for v in cv if v["curvature"]]
    for s_ in smooth:
        better = [f_ for f_ in flat if f_["error"]["rmse"] <= s_["error"]["rmse"]]
        if better:
            L.append(f"\n{s_['facets']} facets with vertex normals (RMSE {s_['error']['rmse']:.2f}) look as close to "
                     f"the smooth tank as {better[0]['facets']} flat facets ({better[0]['faces']} faces against "
                     f"{s_['faces']}).")
            break
    L.append("")

    s = r["scaling"]
    L.append("## 5. Scaling\n")
    L.append(f"![scaling]({charts_rel}/scaling.png)\n")
    th = s["threads"]
    no_gain = [f["faces"] for f in s["faces"] if len(th) > 1 and f[f"scan_ms_{th[-1]}_threads"] >= f["scan_ms_1_threads"]]
    ld = (r.get("load") or {}).get("scaling")
    load_text = (f" The 1-minute load average was {ld['before'][0]:.2f} before this section and "
                 f"{ld['after'][0]:.2f} after it." if ld and ld.get("before") and ld.get("after") else "")
    L.append("Against faces: generated city blocks (a grid of box buildings with the Object Compiler's priority "
             "tree). The scan-line columns are anti-aliased Frames 2+3 with tones and fog, run as the renderer runs "
             "them (interleaved, one priority step at a time, with occlusion culling; \"kept\" counts the faces "
             "projected); 2 threads render two "
             "frames at once (the renderer parallelizes over frames), so the 2-thread figure is wall time per frame "
             "of throughput. Like with like on one thread: point-sampled visibility alone against one Embree ray "
             "per element (the cross-check's caster, robust with a back-face filter, and plain packets: default "
             "flags, rtcIntersect16 over 4×4 elements, no filter), and the anti-aliased tones against Embree at 4×4 "
             "rays per element with tones. Against pixels: the whole pipeline (illumination to Frame 4, FLIR preset) "
             "on the fly-in's middle frames. Fitted log-log slopes: "
             + ", ".join(f"{k.replace('_', ' ')} {v:.2f}" for k, v in slopes.items()) + ". "
             + (f"In {len(no_gain)} of {len(s['faces'])} city sizes the {th[-1]}-thread figure is no better than the "
                f"1-thread one ({', '.join(str(x) for x in no_gain)} faces)." if no_gain else
                (f"Every {th[-1]}-thread figure is better than the 1-thread one." if len(th) > 1 else ""))
             + load_text + "\n")
    extra = [(k, lbl) for k, lbl, _ in LIKE_WITH_LIKE if k in s["faces"][0]]
    L.append("| faces | kept | " + " | ".join(f"scan-line AA ms, {x} thr" for x in th) + " | "
             + " | ".join(f"{lbl} ms" for _, lbl in extra) + " | build ms |")
    L.append("|---:|---:|" + "---:|" * len(th) + "---:|" * len(extra) + "---:|")
    for f in s["faces"]:
        L.append(f"| {f['faces']} | {f['faces_kept']} | " + " | ".join(fmt_ms(f[f'scan_ms_{x}_threads']) for x in th)
                 + " | " + " | ".join(fmt_ms(f[k]) for k, _ in extra) + f" | {f['build_ms']:.0f} |")
    L.append("")
    L.append("| pixels | " + " | ".join(f"frame ms, {x} thr" for x in th) + " |")
    L.append("|---|" + "---:|" * len(th))
    for p in s["pixels"]:
        L.append(f"| {p['width']}×{p['height']} | " + " | ".join(fmt_ms(p[f'frame_ms_{x}_threads']) for x in th) + " |")
    L.append("")
    if "terrain" in r:
        t = r["terrain"]
        L.append("## 6. Terrain levels of detail\n")
        L.append(f"![terrain]({charts_rel}/terrain.png)\n")
        L.append("Generated rough height fields at 10 m spacing (broad hills and ten octaves of ridged noise), "
                 "drawn with terrain levels (`error_px`, scene/terrain_levels.hpp) along a low pass: 100 m above "
                 f"the ground, 8° down, 40°×30°, {t['frames']} frames from 40 % of the grid south of its centre to "
                 "30 % north of it, one thread. \"Frame's terrain\" is selecting the blocks and building the "
                 "frame's faces (before Frame 2); plain Embree casts the same per-frame terrain. \"Every cell\" "
                 "draws the full grid (two triangles per cell) where it fits in the study. Fitted log-log slopes "
                 "against cells: " + ", ".join(f"{k[len('terrain_'):].replace('_', ' ')} {v:.2f}"
                                               for k, v in slopes.items() if k.startswith("terrain_")) + ".\n")
        L.append("| cells | levels built ms | frame's terrain ms | terrain faces | drawn | Frames 2+3 AA ms | "
                 "point ms | plain Embree ms | every cell: faces | every cell: AA ms |")
        L.append("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
        for z in t["sizes"]:
            L.append(f"| {z['cells']} | {z['build_ms']:.0f} | {fmt_ms(z['frame_terrain_ms'])} | "
                     f"{z['terrain_faces']:.0f} | {z['faces_drawn']:.0f} | {fmt_ms(z['frames23_ms'])} | "
                     f"{fmt_ms(z['frames23_point_ms'])} | {fmt_ms(z['embree_plain_ms'])} | "
                     f"{z.get('full_grid_faces', '')} | "
                     f"{fmt_ms(z['full_grid_frames23_ms']) if 'full_grid_frames23_ms' in z else ''} |")
        L.append("")
        L.append(f"Against `error_px` on the {t['sweep_cells']}-cell grid, {t['pass_frames']} frames of the pass: "
                 f"the error of the levels against every cell drawn ({t['full_grid_faces']} faces), the largest "
                 "shift of the skyline (per column, the first element from the top that is not sky), and the pop: "
                 "each frame drawn with its own blocks against the same view drawn with the previous frame's.\n")
        L.append("| error_px | faces drawn | Frames 2+3 AA ms | mean RMSE | worst RMSE | skyline shift px | "
                 "worst pop RMSE | largest pop |")
        L.append("|---:|---:|---:|---:|---:|---:|---:|---:|")
        for v in t["sweep"]:
            L.append(f"| {v['error_px']:g} | {v['faces_drawn']:.0f} | {fmt_ms(v['frames23_ms'])} | "
                     f"{v['rmse_mean']:.3f} | {v['rmse_worst']:.3f} | {v['skyline_shift_px']} | "
                     f"{v['pop_rmse_worst']:.3f} | {v['pop_max_difference']:.1f} |")
        L.append("")
    if r.get("failed_checks"):
        L.append("**Checks that failed in this run:** " + "; ".join(r["failed_checks"]) + "\n")
    L.append(f"The whole study took {r['seconds']:.0f} s.\n")
    return "\n".join(L)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--results", required=True)
    ap.add_argument("--charts", required=True, help="folder for the PNG charts")
    ap.add_argument("--doc", required=True, help="the Markdown page to write")
    ap.add_argument("--check", action="store_true",
                    help="fail (exit 1) if a chart, section or link is missing or a finding's premise is not met")
    ap.add_argument("--check-structure", action="store_true",
                    help="as --check, without the findings' premises (for reduced runs, whose timings "
                         "on a shared machine are no test material)")
    a = ap.parse_args()
    with open(a.results) as f:
        r = json.load(f)
    os.makedirs(a.charts, exist_ok=True)
    written = [visibility_chart(r, a.charts), transfer_chart(r, a.charts), culling_chart(r, a.charts),
               detail_chart(r, a.charts)]
    path, slopes = scaling_chart(r, a.charts)
    written.append(path)
    if "terrain" in r:
        path, terrain_slopes = terrain_chart(r, a.charts)
        written.append(path)
        slopes.update(terrain_slopes)
    rel = os.path.relpath(a.charts, os.path.dirname(os.path.abspath(a.doc)))
    text = page(r, rel, slopes)
    with open(a.doc, "w") as f:
        f.write(text)
    if a.check or a.check_structure:
        missing = [p for p in written if not os.path.getsize(p)]
        for section in ("three most important findings", "Visibility", "Transfer function", "culling",
                        "Fog and curvature", "Scaling") + (("Terrain levels",) if "terrain" in r else ()):
            if section not in text:
                missing.append(section)
        for p in written:
            if os.path.basename(p) not in text:
                missing.append("link to " + p)
        for title, _, holds, premise in findings(r) if a.check else []:
            if not holds:
                missing.append(f"the premise of the finding \"{title}\": {premise}")
        if missing:
            print("study_charts: missing: " + ", ".join(missing), file=sys.stderr)
            return 1
    print(f"wrote {len(written)} charts into {a.charts} and {a.doc}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
