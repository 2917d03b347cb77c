#!/usr/bin/python3
"""The paper's Fig. 4 to 6 as PNG, from the CSV files of `scripts/bench paper` and the admm tests.

  figures.py BUILD OUT

Reads BUILD/bench/paper/runs.csv (one row per run of the paper suite; the run's cycles.csv and
joints.csv in BUILD/bench/paper/<tag>/), BUILD/bench/paper.json (machine, core count) and
BUILD/admm/convergence_<robot>.csv (written by `scripts/test -L admm`). Writes OUT/fig4_*.png,
OUT/fig5_*.png, OUT/fig6_cycle_times.png and says which it skipped and why.
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROBOTS = ("quadruped", "quadruped_arm")
COLORS = {"centralized": "tab:blue", "distributed": "tab:orange"}
DPI = 72


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def column(rows, key):
    return [float(r[key]) for r in rows]


def decorate(ax, xlabel, ylabel, title, fontsize=None):
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=fontsize)
    ax.legend(fontsize=7)


def save(fig, title, out, name, written):
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    path = os.path.join(out, name)
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    written.append(path)


def machine_line(build, cores=True):
    try:
        with open(os.path.join(build, "bench", "paper.json")) as f:
            report = json.load(f)
        return report["machine"] + (", %d cores used" % report["cores"] if cores else "")
    except (OSError, ValueError, KeyError):
        return "machine unknown (no bench/paper.json)"


def lockstep_runs(runs, robot, mode):
    return [r for r in runs if r["robot"] == robot and r["mode"] == mode and r["clock"] == "lockstep"
            and r["partition"] == "default" and r["ok"] == "1" and "1core" not in r["tag"]
            and "equal_budget" not in r["tag"] and "_admm" not in r["tag"] and "_stand_up" not in r["tag"]]


def fig4_iterations(build, out, machine, written, skipped):
    paths = {r: os.path.join(build, "admm", "convergence_%s.csv" % r) for r in ROBOTS}
    have = {r: p for r, p in paths.items() if os.path.exists(p)}
    if not have:
        skipped.append("fig4_admm_iterations.png: no build/admm/convergence_<robot>.csv (run scripts/test -L admm)")
        return
    fig, axes = plt.subplots(1, len(have), figsize=(5 * len(have), 3.6), squeeze=False)
    for ax, (robot, path) in zip(axes[0], have.items()):
        rows = read_csv(path)
        it = column(rows, "iteration")
        mean, std = column(rows, "mean_residual"), column(rows, "std_residual")
        ax.fill_between(it, column(rows, "min_residual"), column(rows, "max_residual"), alpha=0.2, label="min..max")
        ax.fill_between(it, [max(m - s, 1e-12) for m, s in zip(mean, std)], [m + s for m, s in zip(mean, std)],
                        alpha=0.35, label="mean +- std")
        ax.plot(it, mean, "k-", lw=1.5, label="mean")
        ax.axhline(1e-3, color="r", ls="--", lw=1, label="epsilon 1e-3")
        ax.set_yscale("log")
        decorate(ax, "ADMM iteration", "primal residual ||r||_2", robot)
    save(fig, "Fig. 4 (left): residual per ADMM iteration, random starts (admm tests, N = 20)\n" + machine,
         out, "fig4_admm_iterations.png", written)


def fig4_closed_loop(paper, runs, out, machine, written, skipped):
    robots = [r for r in ROBOTS if lockstep_runs(runs, r, "distributed")]
    if not robots:
        skipped.append("fig4_closed_loop_residual.png: no distributed lockstep run in runs.csv")
        return
    fig, axes = plt.subplots(1, len(robots), figsize=(max(6, 5 * len(robots)), 3.6), squeeze=False)
    for ax, robot in zip(axes[0], robots):
        for run in lockstep_runs(runs, robot, "distributed"):
            rows = read_csv(os.path.join(paper, run["tag"], "cycles.csv"))
            t = column(rows, "sim_time_s")
            ax.plot(t, [max(x, 1e-9) for x in column(rows, "residual")], lw=0.8, label="seed %s" % run["seed"])
            # Cycles not commanded from a fresh plan: fallback (shifted plan) or safe stand.
            bad = [ti for ti, row in zip(t, rows) if row["mode"] in ("fallback", "safe_stand")]
            if bad:
                ax.plot(bad, [0.03] * len(bad), "|", color="r", ms=4, transform=ax.get_xaxis_transform())
        ax.set_yscale("log")
        decorate(ax, "simulated time, s", "||r||_2 after the cycle",
              "%s, distributed (red ticks: fallback / safe stand)" % robot, fontsize=8)
    save(fig, "Fig. 4 (right): ADMM residual over time in closed loop, one ADMM iteration per cycle\n" + machine,
         out, "fig4_closed_loop_residual.png", written)


def fig4_budget(paper, runs, out, machine, written, skipped):
    """The closed-loop residual against the cycle time, one point per ADMM iterations per cycle."""
    curves = {}
    for robot in ROBOTS:
        points = []
        for n in (1, 2, 3, 4):
            tag = "%s_distributed_s1" % robot if n == 1 else "%s_distributed_admm%d_s1" % (robot, n)
            if not any(r["tag"] == tag and r["ok"] == "1" for r in runs):
                continue
            rows = read_csv(os.path.join(paper, tag, "cycles.csv"))
            residual = column(rows, "residual")
            cycle = sorted(column(rows, "cycle_s"))
            points.append((n, 1e3 * cycle[len(cycle) // 2], sum(residual) / len(residual)))
        if len(points) > 1:
            curves[robot] = points
    if not curves:
        skipped.append("fig4_residual_budget.png: no distributed_admm<n> runs in runs.csv")
        return
    fig, ax = plt.subplots(figsize=(6, 3.6))
    for robot, points in curves.items():
        ax.plot([p[1] for p in points], [p[2] for p in points], "o-", label=robot)
        for n, ms, res in points:
            ax.annotate("%d" % n, (ms, res), textcoords="offset points", xytext=(4, 4), fontsize=7)
    ax.axvline(20.0, color="r", ls="--", lw=1, label="20 ms period")
    ax.axhline(2e-3, color="k", ls=":", lw=1, label="2e-3 (paper: ~1e-3)")
    ax.set_yscale("log")
    decorate(ax, "MPC cycle p50, ms", "mean ||r||_2 over the cycles",
             "ADMM iterations per cycle (labels), seed 1, lockstep", fontsize=8)
    save(fig, "Fig. 4 (budget): closed-loop residual against the cycle time\n" + machine,
         out, "fig4_residual_budget.png", written)


def fig5(paper, runs, out, machine, written, skipped):
    for robot in ROBOTS:
        pair = {}
        for mode in ("centralized", "distributed"):
            seeds = {r["seed"]: r for r in lockstep_runs(runs, robot, mode)}
            pair[mode] = seeds
        common = sorted(set(pair["centralized"]) & set(pair["distributed"]))
        name = "fig5_phase_%s.png" % robot
        if not common:
            skipped.append("%s: no centralized and distributed lockstep runs of the same seed" % name)
            continue
        seed = common[0]
        data = {m: read_csv(os.path.join(paper, pair[m][seed]["tag"], "joints.csv")) for m in pair}
        joints = [k[2:] for k in data["centralized"][0] if k.startswith("q_")]
        cols = 6
        rows_n = (len(joints) + cols - 1) // cols
        fig, axes = plt.subplots(rows_n, cols, figsize=(2.2 * cols, 2.0 * rows_n), squeeze=False)
        for k, joint in enumerate(joints):
            ax = axes[k // cols][k % cols]
            for mode in ("centralized", "distributed"):
                ax.plot(column(data[mode], "q_" + joint), column(data[mode], "v_" + joint), lw=0.6,
                        color=COLORS[mode], label=mode)
            ax.set_title(joint, fontsize=7)
            ax.tick_params(labelsize=6)
            if k % cols == 0:
                ax.set_ylabel("qdot, rad/s", fontsize=7)
            if k // cols == rows_n - 1:
                ax.set_xlabel("q, rad", fontsize=7)
        for k in range(len(joints), rows_n * cols):
            axes[k // cols][k % cols].axis("off")
        axes[0][0].legend(fontsize=6)
        # Issue 8: the RMS difference per joint, distributed against centralized, over the cycles
        # both runs have (lockstep, same seed: row k is the same simulated time in both files).
        n = min(len(data["centralized"]), len(data["distributed"]))
        rms_path = os.path.join(out, "fig5_rms_%s.csv" % robot)
        with open(rms_path, "w") as f:
            f.write("joint,q_rms_rad,qdot_rms_rad_s,cycles\n")
            for k, joint in enumerate(joints):
                dq = [a - b for a, b in zip(column(data["centralized"][:n], "q_" + joint),
                                            column(data["distributed"][:n], "q_" + joint))]
                dv = [a - b for a, b in zip(column(data["centralized"][:n], "v_" + joint),
                                            column(data["distributed"][:n], "v_" + joint))]
                q_rms = (sum(x * x for x in dq) / n) ** 0.5 if n else float("nan")
                v_rms = (sum(x * x for x in dv) / n) ** 0.5 if n else float("nan")
                f.write("%s,%.6g,%.6g,%d\n" % (joint, q_rms, v_rms, n))
                axes[k // cols][k % cols].set_title("%s (RMS %.3f rad, %.2f rad/s)" % (joint, q_rms, v_rms), fontsize=6)
        written.append(rms_path)
        save(fig, "Fig. 5: joint phase portraits, %s, seed %s, lockstep, centralized against distributed\n%s"
             % (robot, seed, machine), out, name, written)


def fig6(paper, runs, out, machine, written, skipped):
    robots = [r for r in ROBOTS if lockstep_runs(runs, r, "centralized") or lockstep_runs(runs, r, "distributed")]
    if not robots:
        skipped.append("fig6_cycle_times.png: no lockstep run in runs.csv")
        return
    fig, axes = plt.subplots(1, len(robots), figsize=(max(6, 5 * len(robots)), 3.6), squeeze=False)
    for ax, robot in zip(axes[0], robots):
        samples = {}
        for mode in ("centralized", "distributed"):
            ms, fallback = [], 0
            for run in lockstep_runs(runs, robot, mode):
                rows = read_csv(os.path.join(paper, run["tag"], "cycles.csv"))
                ms += [1e3 * x for x in column(rows, "cycle_s")]
                fallback += sum(1 for r in rows if r["mode"] in ("fallback", "safe_stand"))
            if ms:
                samples[mode] = (ms, fallback)
        everything = [x for ms, _ in samples.values() for x in ms]
        lo, hi = min(everything + [20.0]), max(everything)
        bins = [lo + (hi - lo) * k / 50 for k in range(51)]  # the same bins for both modes
        for mode, (ms, fallback) in samples.items():
            label = "%s (%d cycles%s)" % (mode, len(ms), ", %d fallback" % fallback if fallback else "")
            ax.hist(ms, bins=bins, alpha=0.6, color=COLORS[mode], label=label)
        ax.axvline(20.0, color="r", ls="--", lw=1, label="20 ms period (50 Hz)")
        decorate(ax, "wall-clock MPC cycle, ms", "cycles", robot)
    save(fig, "Fig. 6: MPC cycle times, lockstep, N = 50, one ADMM iteration per cycle\n" + machine,
         out, "fig6_cycle_times.png", written)


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    build, out = sys.argv[1], sys.argv[2]
    os.makedirs(out, exist_ok=True)
    paper = os.path.join(build, "bench", "paper")
    runs_csv = os.path.join(paper, "runs.csv")
    runs = read_csv(runs_csv) if os.path.exists(runs_csv) else []
    machine = machine_line(build)
    written, skipped = [], []
    fig4_iterations(build, out, machine_line(build, cores=False) + ", in-process ADMM", written, skipped)
    if not runs:
        skipped.append("Fig. 4 (closed loop), 5, 6: no %s (run scripts/bench paper)" % runs_csv)
    else:
        fig4_closed_loop(paper, runs, out, machine, written, skipped)
        fig4_budget(paper, runs, out, machine, written, skipped)
        fig5(paper, runs, out, machine, written, skipped)
        fig6(paper, runs, out, machine, written, skipped)
    for path in written:
        print("figures: wrote %s (%d kB)" % (path, (os.path.getsize(path) + 512) // 1024))
    for why in skipped:
        print("figures: skipped %s" % why)
    return 0 if written else 1


if __name__ == "__main__":
    sys.exit(main())
