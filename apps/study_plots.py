#!/usr/bin/python3
"""Plots of `tide study` (apps/study.cpp), which runs this script as
    /usr/bin/python3 apps/study_plots.py DIR
It reads DIR/study.csv, DIR/cases.csv and DIR/series/run_N.csv and writes into DIR:
  study.png                    error against wall time of every case (one panel each, log-log),
                               the Pareto front (study.csv's pareto column: runs of the case's
                               own model that no other such run of the same seeding is at least
                               as fast and as accurate as, and better in one) as a line per
                               seeding; runs with another physical model (the case's extra
                               overrides) hollow, off the front
  pareto_CASE.png              the same panel alone, larger, the front and other models labelled
  convergence.png              error against resolution for every resolution sweep of 3 or more
                               sizes, with the least-squares order, for the cases whose error is
                               against a solution the grid converges to (cases.csv's no_order
                               empty; removed when there is none)
  martin_moyce_curves.png      surge front and column height against T for the resolution sweep,
                               with the experiment's points
  wave_maker_gauges.png        the wave maker's surface elevation at its three gauges against
                               time for the resolution sweep, linear theory's crest and trough
                               over each gauge's fit window
Needs numpy and matplotlib (Debian: python3-matplotlib).
"""

import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib import ticker  # noqa: E402
import numpy as np  # noqa: E402

SWEEP_MARKERS = {"resolution": "o", "resolution_pic": "o", "transfer": "s", "solver": "^",
                 "tolerance": "v", "cfl": "D", "threads": "P", "solver_tolerance": "^", "resolution_clamp": "*",
                 "reflection": "X", "resolution_reflection": "h", "cfl_reflection": "d",
                 "transfer_reflection": "p", "free_slip": "<", "wall_law_floor": ">",
                 "no_surface_tension": "8"}


def read_rows(directory):
    with open(os.path.join(directory, "study.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        for key in ("wall_s", "error", "resolution", "cfl", "tolerance", "flip_ratio"):
            r[key] = float(r[key])
    return rows


def read_cases(directory):
    """case -> {resolution_unit, error, no_order} from DIR/cases.csv ({} for an older study)."""
    path = os.path.join(directory, "cases.csv")
    if not os.path.exists(path):
        return {}
    with open(path, newline="") as f:
        return {r["case"]: r for r in csv.DictReader(f)}


def error_label(info):
    """The y axis: the case's error as cases.csv defines it ("... error = WHAT"), else "error"."""
    what = info.get("error", "")
    return "error: " + what.split("error = ", 1)[1] if "error = " in what else "error"


def wrapped(text, width=60):
    lines, line = [], ""
    for word in text.split():
        if line and len(line) + 1 + len(word) > width:
            lines.append(line)
            line = word
        else:
            line = (line + " " + word).strip()
    return "\n".join(lines + [line])


def transfer_label(r):
    reflection = "+refl" if r.get("advection_reflection", "0") == "1" else ""
    if r["transfer"] == "flip" and r["flip_ratio"] != 1.0:
        return "flip%g%s" % (r["flip_ratio"], reflection)
    return r["transfer"] + reflection


def run_label(r):
    sweep = r["sweep"]
    if sweep.startswith("resolution"):
        return "%d %s" % (r["resolution"], transfer_label(r) if sweep in ("resolution_pic", "resolution_reflection") else r["seeding"] if r["case"] == "resting_pool" else "")
    if sweep in ("transfer", "transfer_reflection", "reflection"):
        return transfer_label(r)
    if sweep == "cfl_reflection":
        return "cfl %g +refl" % r["cfl"]
    if sweep == "free_slip":
        return "%d free-slip" % r["resolution"]
    if sweep == "wall_law_floor":
        return "%d law-of-the-wall floor" % r["resolution"]
    if sweep == "no_surface_tension":
        return "%d no surface tension" % r["resolution"]
    if sweep == "solver":
        return r["pressure_solver"]
    if sweep == "tolerance":
        return "tol %g" % r["tolerance"]
    if sweep == "solver_tolerance":
        return "%s %g" % (r["pressure_solver"], r["tolerance"])
    if sweep == "cfl":
        return "cfl %g" % r["cfl"]
    if sweep == "threads":
        return "%s thr" % r["threads"]
    return sweep


def is_model_variant(r):
    """A run with a physical model of its own (the case's extra overrides), not a setting of the
    case's model: drawn hollow; study.csv never puts it on the case's Pareto front."""
    return r.get("overrides", "") != ""


def pareto(rows):
    """The Pareto fronts as study.csv marks them (apps/study.cpp, pareto_front), one per seeding,
    each by wall time."""
    fronts = {}
    for r in rows:
        if r.get("pareto") == "1":
            fronts.setdefault(r["seeding"], []).append(r)
    return [sorted(f, key=lambda r: r["wall_s"]) for _, f in sorted(fronts.items())]


def floor_error(e):
    return max(e, 1e-16)


def pareto_panel(ax, case, rows, label_points, info):
    sweeps = sorted(set(r["sweep"] for r in rows))
    for sweep in sweeps:
        in_sweep = [r for r in rows if r["sweep"] == sweep]
        # A sweep run under more than one seeding (the resting pool's lattice and jittered
        # pools, errors six decades apart) gets a legend entry per seeding.
        seedings = sorted(set(r["seeding"] for r in in_sweep))
        for seeding in seedings:
            mine = [r for r in in_sweep if r["seeding"] == seeding]
            variant = all(is_model_variant(r) for r in mine)
            label = sweep + (", %s seeding" % seeding if len(seedings) > 1 else "")
            ax.scatter([max(r["wall_s"], 1e-4) for r in mine], [floor_error(r["error"]) for r in mine],
                       marker=SWEEP_MARKERS.get(sweep, "o"), s=28, alpha=0.8,
                       label=label + (" (other model)" if variant else ""),
                       **({"facecolors": "none", "edgecolors": "C7"} if variant else {}))
    fronts = pareto(rows)
    for k, line in enumerate(fronts):
        xs = [max(r["wall_s"], 1e-4) for r in line]
        ys = [floor_error(r["error"]) for r in line]
        ax.plot(xs, ys, "k-", lw=1.2, alpha=0.7,
                label=("Pareto front" + (" per seeding" if len(fronts) > 1 else "")) if k == 0 else None)
        ax.scatter(xs, ys, facecolors="none", edgecolors="k", s=90, lw=1.2)
    front = [r for line in fronts for r in line]
    ax.set_xscale("log")
    ax.set_yscale("log")
    if label_points:
        # The front and the other models labelled (the rest crowd the baseline; the legend names
        # their sweep), each label at the first of a few offsets that keeps it clear of the
        # labels already placed, or left out.
        ax.figure.canvas.draw()  # fixes the transform from data to pixels
        placed = []
        offsets = [(3, 3), (3, -9), (-3, 3), (-3, -9), (3, 12), (3, -18)]
        for r in sorted(rows, key=lambda r: (r not in front, r["wall_s"])):
            if r not in front and not is_model_variant(r):
                continue
            point = (max(r["wall_s"], 1e-4), floor_error(r["error"]))
            px, py = ax.transData.transform(point) * 72.0 / ax.figure.dpi  # in points
            text = run_label(r)
            width = 3.4 * len(text) + 2  # points, at fontsize 6
            for dx, dy in offsets:
                x0 = px + dx if dx > 0 else px + dx - width
                box = (x0, py + dy, x0 + width, py + dy + 8)
                if all(box[2] < b[0] or box[0] > b[2] or box[3] < b[1] or box[1] > b[3] for b in placed):
                    placed.append(box)
                    ax.annotate(text, point, fontsize=6, xytext=(dx, dy), textcoords="offset points",
                                ha="left" if dx > 0 else "right")
                    break
    errors = [floor_error(r["error"]) for r in rows]
    if errors and max(errors) < 10 * min(errors):
        # Within a decade a log axis has one power of ten at most, and its minor ticks stop at
        # the next (0.063-0.16 showed 0.07, 0.08, 0.09 and nothing above 0.1): evenly spaced
        # round values instead, labelled.
        ax.yaxis.set_major_locator(ticker.MaxNLocator(nbins=6))
        ax.yaxis.set_major_formatter(ticker.FormatStrFormatter("%.3g"))
        ax.yaxis.set_minor_formatter(ticker.NullFormatter())
        ax.tick_params(axis="y", which="major", labelsize=7)
    ax.set_xlabel("wall seconds")
    ax.set_ylabel(wrapped(error_label(info), 45), fontsize=7)
    ax.set_title(case, fontsize=9)
    ax.grid(True, which="both", alpha=0.3)


def fitted_order(res, err):
    x = np.log(np.asarray(res, dtype=float))
    y = np.log(np.asarray(err, dtype=float))
    if len(x) < 2:
        return float("nan")
    return -np.polyfit(x, y, 1)[0]


def read_series(directory, run_id):
    path = os.path.join(directory, "series", "run_%s.csv" % run_id)
    series = {}
    if not os.path.exists(path):
        return series
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            series.setdefault(row["name"], ([], []))
            series[row["name"]][0].append(float(row["x"]))
            series[row["name"]][1].append(float(row["y"]))
    return series


def main(directory):
    rows = read_rows(directory)
    infos = read_cases(directory)
    if rows and "pareto" not in rows[0]:
        print("study_plots: study.csv has no pareto column (an older tide wrote it): no Pareto "
              "front drawn; rerun tide study", file=sys.stderr)
    cases = []
    for r in rows:
        if r["case"] not in cases:
            cases.append(r["case"])

    # Error against wall time, all cases.
    cols = 3
    nrows = math.ceil(len(cases) / cols)
    fig, axes = plt.subplots(nrows, cols, figsize=(5 * cols, 3.8 * nrows), squeeze=False)
    for k, case in enumerate(cases):
        pareto_panel(axes[k // cols][k % cols], case, [r for r in rows if r["case"] == case], False,
                     infos.get(case, {}))
        axes[k // cols][k % cols].legend(fontsize=6, framealpha=0.5)  # points behind it stay visible
    for k in range(len(cases), nrows * cols):
        axes[k // cols][k % cols].axis("off")
    fig.suptitle("tide study: error against wall time (Pareto front: no run of the case's model "
                 "and seeding is both as fast and as accurate, and better in one)")
    fig.tight_layout(rect=(0, 0, 1, 0.97))  # the title clear of the first row's
    fig.savefig(os.path.join(directory, "study.png"), dpi=110)
    plt.close(fig)

    for case in cases:
        fig, ax = plt.subplots(figsize=(9, 5))
        pareto_panel(ax, case, [r for r in rows if r["case"] == case], True, infos.get(case, {}))
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
        fig.tight_layout()
        fig.savefig(os.path.join(directory, "pareto_%s.png" % case), dpi=110)
        plt.close(fig)

    # Convergence: every resolution sweep with at least 3 sizes.
    groups = {}
    for r in rows:
        if infos.get(r["case"], {}).get("no_order", "") != "":
            continue  # no solution the grid converges to (an experiment, a pool at rest)
        if r["sweep"].startswith("resolution"):
            key = (r["case"], r["sweep"], transfer_label(r))
            if r["case"].startswith("poisson"):
                key = (r["case"], r["sweep"], "theta clamp %s" % r["min_surface_fraction"])
            groups.setdefault(key, []).append(r)
    groups = {k: sorted(v, key=lambda r: r["resolution"]) for k, v in groups.items() if len(v) >= 3}
    if groups:
        n = len(groups)
        cols = min(3, n)
        nrows = math.ceil(n / cols)
        fig, axes = plt.subplots(nrows, cols, figsize=(5 * cols, 3.8 * nrows), squeeze=False)
        for k, (key, mine) in enumerate(sorted(groups.items())):
            ax = axes[k // cols][k % cols]
            res = [r["resolution"] for r in mine]
            measures = [("error", "error")]
            if "gradient_error" in mine[0] and mine[0]["gradient_error"] != "":
                measures = [("pressure_error", "pressure"), ("gradient_error", "gradient")]
            for column, name in measures:
                err = [floor_error(float(r[column])) for r in mine]
                order = fitted_order(res, err)
                ax.loglog(res, err, "o-", label="%s: order %.2f" % (name, order))
            ax.set_xlabel("resolution [%s]" % infos.get(key[0], {}).get("resolution_unit", "cells"))
            ax.set_ylabel("relative max-norm error" if len(measures) > 1
                          else wrapped(error_label(infos.get(key[0], {})), 45), fontsize=7)
            # The sizes themselves as ticks (log-axis minor labels ran together).
            ax.set_xticks(res)
            ax.xaxis.set_major_formatter(ticker.FormatStrFormatter("%g"))
            ax.xaxis.set_minor_formatter(ticker.NullFormatter())
            ax.set_title("%s (%s, %s)" % key, fontsize=9)
            ax.grid(True, which="both", alpha=0.3)
            ax.legend(fontsize=7)
        for k in range(n, nrows * cols):
            axes[k // cols][k % cols].axis("off")
        fig.suptitle("tide study: convergence with fitted least-squares orders")
        fig.tight_layout(rect=(0, 0, 1, 0.96))
        fig.savefig(os.path.join(directory, "convergence.png"), dpi=110)
        plt.close(fig)
    else:
        stale = os.path.join(directory, "convergence.png")
        if os.path.exists(stale):  # an earlier study's, in the same directory
            os.remove(stale)
        print("study_plots: convergence.png not drawn: no resolution sweep of a converging case "
              "here has 3 or more sizes (a --quick study gives 2 to most cases)", file=sys.stderr)

    # Martin & Moyce curves of the resolution sweeps: the case's no-slip walls (solid), the floor's
    # law of the wall (dashed) and the inviscid scene's free-slip walls (dash-dotted).
    wall_models = {"resolution": ("-", ", no-slip"), "wall_law_floor": ("--", ", law-of-the-wall floor"),
                   "free_slip": ("-.", ", free-slip, inviscid")}
    mm = sorted([r for r in rows if r["case"] == "martin_moyce" and r["sweep"] in wall_models],
                key=lambda r: (list(wall_models).index(r["sweep"]), r["resolution"]))
    if mm:
        fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.2))
        data = None
        for r in mm:
            s = read_series(directory, r["run"])
            if not s:
                continue
            data = s
            style, model = wall_models[r["sweep"]]
            name = "Tide, %d cells per a%s" % (r["resolution"], model)
            colour = "C%d" % (int(round(math.log2(r["resolution"]))) % 10)  # one per resolution
            a1.plot(s["Z"][0], s["Z"][1], style, color=colour, label=name)
            a2.plot(s["H"][0], s["H"][1], style, color=colour, label=name)
        if data:
            a1.plot(data["Z_exp"][0], data["Z_exp"][1], "kx", label="Martin & Moyce 1952")
            a2.plot(data["H_exp"][0], data["H_exp"][1], "kx", label="Martin & Moyce 1952")
        t = np.linspace(0, 3.5, 50)
        a1.plot(t, 1 + 2 * t, "k:", lw=1, label="Ritter bound 1 + 2T")
        a1.set_xlim(0, 3.5)
        a1.set_ylim(0.9, 6)
        a2.set_xlim(0, 3.5)
        a2.set_ylim(0, 1.05)
        a1.set_xlabel("T = t sqrt(g/a) (simulation shifted by the documented gate delay)")
        a2.set_xlabel("T = t sqrt(g/a) (shifted likewise)")
        a1.set_ylabel("surge front Z = z/a")
        a2.set_ylabel("column height H = h/a")
        for a in (a1, a2):
            a.grid(True, alpha=0.3)
            a.legend(fontsize=7)
        fig.suptitle("Dam break, square column: Tide against Martin & Moyce (1952)")
        fig.tight_layout()
        fig.savefig(os.path.join(directory, "martin_moyce_curves.png"), dpi=110)
        plt.close(fig)

    # Wave maker: each gauge's elevation against time for the resolution sweep, with linear
    # theory's crest and trough (about the fitted mean level) over the gauge's fit window.
    wm = sorted([r for r in rows if r["case"] == "wave_maker" and r["sweep"] == "resolution"],
                key=lambda r: r["resolution"])
    if wm:
        gauges = [("g2", 2), ("g3", 3), ("g4", 4)]
        fig, axes = plt.subplots(len(gauges), 1, figsize=(11, 7), sharex=True)
        for k, r in enumerate(wm):
            s = read_series(directory, r["run"])
            for a, (g, depths) in zip(axes, gauges):
                if "eta_" + g not in s:
                    continue
                a.plot(s["eta_" + g][0], s["eta_" + g][1], color="C%d" % k, lw=0.9,
                       label="Tide, %d cells per depth (height %.3f of theory)"
                       % (r["resolution"], float(r["height_ratio_" + g])))
        base = wm[-1]
        half = float(base["height_theory"]) / 2
        for a, (g, depths) in zip(axes, gauges):
            t0, t1 = float(base["window_start_" + g]), float(base["window_end_" + g])
            mean = float(base["mean_level_" + g])
            a.axvspan(t0, t1, color="0.92", zorder=0)
            a.hlines([mean + half, mean - half], t0, t1, colors="k", linestyles="--", lw=1,
                     label="linear theory, crest and trough")
            a.set_ylabel("elevation [m]")
            a.set_title("gauge %d depths from the piston (fit window shaded)" % depths, fontsize=9)
            a.grid(True, alpha=0.3)
            low, high = a.get_ylim()
            a.set_ylim(low, high + 0.6 * (high - low))  # room for the legend above the waves
            a.legend(fontsize=7, loc="upper left", ncol=2)
        axes[-1].set_xlabel("t [s]")
        fig.suptitle("Piston wave maker: Tide against linear wave-maker theory")
        fig.tight_layout()
        fig.savefig(os.path.join(directory, "wave_maker_gauges.png"), dpi=100)
        plt.close(fig)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: study_plots.py DIR")
    main(sys.argv[1])
