"""Charts for tools/bench_methods.py (matplotlib, Agg backend): the speed-against-accuracy chart, the
stability sweeps and the flicker bars."""
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# One colour and marker per method family, shared by every figure.
STYLE = {
    "blend": ("tab:blue", "o"), "k-buffer": ("tab:cyan", "s"), "unsorted": ("tab:orange", "v"),
    "zbuffer": ("tab:red", "x"), "wboit": ("tab:purple", "D"), "raytrace": ("tab:green", "^"),
    "blend-shadows": ("tab:gray", "P"), "blend-dom": ("tab:brown", "h"), "blend dom": ("tab:brown", "h"),
    "blend-lists": ("tab:pink", "<"), "blend lists": ("tab:pink", "<"), "blend-independent": ("navy", ">"),
    "blend-seed": ("magenta", "d"), "blend seed": ("magenta", "d"), "blend binary": ("tab:gray", "P"),
    "mitsuba": ("tab:olive", "*"), "reference": ("black", "*"),
}


def _style(method):
    for key in sorted(STYLE, key=len, reverse=True):
        if method.startswith(key):
            return STYLE[key]
    return ("black", ".")


def pareto(points):
    """Indices of the points (time, error) not dominated by another (faster and at least as accurate)."""
    order = sorted(range(len(points)), key=lambda i: (points[i][0], points[i][1]))
    front, best = [], math.inf
    for i in order:
        if points[i][1] < best:
            front.append(i)
            best = points[i][1]
    return front


def _short(row):
    s = row["setting"].replace(" (default)", "")
    return (s.replace("hair shadows off", "no hair shadow").replace("spp=", "").replace("dom-res=", "")
            .replace("res=", ""))


def chart(rows, path):
    """FLIP against frame time, log-log, one panel per scene, Pareto front as a step line. The time is
    wall_ms (submit to readback of one frame): lavapipe's timestamps do not bracket all of a
    submission's work, so the sum of per-pass GPU times undercounts it there."""
    scenes = list(dict.fromkeys(r["scene"] for r in rows))
    cols = min(2, len(scenes))
    nrows = math.ceil(len(scenes) / cols)
    fig, axes = plt.subplots(nrows, cols, figsize=(6.2 * cols, 4.4 * nrows), squeeze=False)
    for ax, scene in zip(axes.flat, scenes):
        pts = [r for r in rows if r["scene"] == scene and r["method"] != "reference"
               and float(r["flip"]) > 0 and math.isfinite(float(r["flip"]))]
        xy = [(float(r["wall_ms"]), float(r["flip"])) for r in pts]
        seen = set()
        for r, (x, y) in zip(pts, xy):
            c, m = _style(r["method"])
            ax.scatter(x, y, color=c, marker=m, s=36, label=None if r["method"] in seen else r["method"], zorder=3)
            seen.add(r["method"])
            label = _short(r)
            if label:
                ax.annotate(label, (x, y), textcoords="offset points", xytext=(4, 3), fontsize=6.5, color=c)
        front = [xy[i] for i in pareto(xy)]
        if front:
            fx, fy = zip(*front)
            ax.step(fx, fy, where="post", color="k", lw=1, alpha=0.6, zorder=2, label="Pareto front")
            ax.scatter(fx, fy, s=110, facecolors="none", edgecolors="k", lw=0.8, zorder=4)
        ref = [r for r in rows if r["scene"] == scene and r["method"] == "reference"]
        w, h = (pts[0]["width"], pts[0]["height"]) if pts else ("?", "?")
        title = f"{scene} ({w}x{h})"
        if ref:
            title += f", reference {ref[0]['setting']} = {float(ref[0]['wall_ms']) / 1000:.0f} s"
        ax.set(xscale="log", yscale="log", xlabel="frame time, ms (submit to readback; lavapipe, 2 CPU cores)",
               ylabel="mean FLIP vs reference", title=title)
        ax.grid(True, which="both", alpha=0.25)
        ax.legend(fontsize=7, loc="best")
    for ax in list(axes.flat)[len(scenes):]:
        ax.axis("off")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


SWEEP_LABELS = {
    "thickness": "projected strand width, px",
    "density": "strands on the head",
    "light_elevation": "sun elevation above the horizon, degrees (grazing at left)",
    "shadow_res": "shadow-buffer resolution, texels per side",
}


def sweeps(rows, out):
    """One figure per sweep: FLIP (and RMSE) against the swept value, a line per method."""
    for sweep in dict.fromkeys(r["sweep"] for r in rows):
        sub = [r for r in rows if r["sweep"] == sweep]
        fig, axes = plt.subplots(1, 2, figsize=(11, 4))
        for method in dict.fromkeys(r["method"] for r in sub):
            pts = sorted((float(r["value"]), float(r["flip"]), float(r["rmse"])) for r in sub if r["method"] == method)
            c, m = _style(method)
            xs = [p[0] for p in pts]
            axes[0].plot(xs, [p[1] for p in pts], color=c, marker=m, label=method)
            axes[1].plot(xs, [p[2] for p in pts], color=c, marker=m, label=method)
        for ax, what in zip(axes, ("mean FLIP", "RMSE (linear)")):
            ax.set(xscale="log", yscale="log", xlabel=SWEEP_LABELS.get(sweep, sweep), ylabel=what + " vs reference")
            ax.grid(True, which="both", alpha=0.25)
        axes[0].legend(fontsize=8)
        fig.suptitle(f"Stability: error against {SWEEP_LABELS.get(sweep, sweep)}")
        fig.tight_layout()
        fig.savefig(os.path.join(out, f"sweep_{sweep}.png"), dpi=80)
        plt.close(fig)


def flicker(rows, step_px, path):
    """Bars of flicker (mean frame-to-frame change minus the reference's) per method."""
    rows = [r for r in rows if r["method"] != "reference"]
    fig, ax = plt.subplots(figsize=(7, 3.8))
    names = [r["method"] for r in rows]
    vals = [float(r["flicker"]) for r in rows]
    ax.bar(names, vals, color=[_style(n)[0] for n in names])
    ax.axhline(0, color="k", lw=0.8)
    ax.set(ylabel="flicker: mean |frame-to-frame change|\nminus the reference's (linear)",
           title=f"Temporal stability: camera moving {step_px} px per frame")
    ax.grid(True, axis="y", alpha=0.25)
    plt.setp(ax.get_xticklabels(), rotation=20, ha="right")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
