"""Plots the rotating-container comparison of PIC, FLIP and APIC (README, "Transfer schemes").

Input: the CSV that tests/scenes/rotating_container_test.cpp writes when TIDE_TRANSFER_STUDY_CSV
is set (columns scheme,time,kinetic_energy,angular_momentum; one revolution per second).
Output: a PNG with the kinetic energy and the angular momentum relative to their start against
revolutions, and on stdout a Markdown table of both ratios after each revolution (each quarter of one in a
run shorter than two).

Usage: /usr/bin/python3 apps/docs/plot_transfer_comparison.py IN.csv OUT.png
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

SCHEMES = [("pic", "PIC"), ("flip", "FLIP"), ("apic", "APIC")]


def read(path):
    runs = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            r = runs.setdefault(row["scheme"], {"t": [], "ke": [], "l": []})
            r["t"].append(float(row["time"]))
            r["ke"].append(float(row["kinetic_energy"]))
            r["l"].append(float(row["angular_momentum"]))
    return runs


def ratio_at(run, key, t):
    """The ratio to the start at the sample nearest to time t."""
    i = min(range(len(run["t"])), key=lambda k: abs(run["t"][k] - t))
    return run[key][i] / run[key][0]


def main(csv_path, png_path):
    runs = read(csv_path)
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8), dpi=100)
    for key, ax, title in [("l", axes[0], "angular momentum / start"),
                           ("ke", axes[1], "kinetic energy / start")]:
        for scheme, label in SCHEMES:
            if scheme not in runs:
                continue
            r = runs[scheme]
            ax.plot(r["t"], [v / r[key][0] for v in r[key]], label=label)
        ax.set_xlabel("revolutions (= simulated seconds)")
        ax.set_title(title)
        ax.grid(True, alpha=0.3)
    axes[0].legend()
    fig.suptitle("Rigid rotation in a free-slip circular container, inviscid, no gravity")
    fig.tight_layout()
    fig.savefig(png_path)

    last = max(max(r["t"]) for r in runs.values())
    step = 1.0 if last >= 2.0 else 0.25  # whole revolutions, or quarters of a short run
    revs = [step * k for k in range(1, int(round(last / step)) + 1)]
    print("| scheme | quantity | " + " | ".join(f"{n:g} rev" for n in revs) + " |")
    print("|---|---|" + "---|" * len(revs))
    for scheme, label in SCHEMES:
        if scheme not in runs:
            continue
        for key, name in [("l", "angular momentum"), ("ke", "kinetic energy")]:
            cells = " | ".join(f"{ratio_at(runs[scheme], key, n):.4f}" for n in revs)
            print(f"| {label} | {name} | {cells} |")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
