"""Fig. 7: mean best-so-far Q against grasp evaluations, planner (red) vs random sampler (blue).

Planner: the Tables II-IV episodes, whose records carry the best-so-far Q after every evaluation
(the K phase then the restarts in order) as its steps (`--curve-steps`), for the joystick and the teapot. Sampler: `trigrasp sample` with the
same mu, m and torque scale, 5000 evaluations (Sec. V-A) or, when the planner's mean evaluation
count is larger, that count rounded up to a thousand, so that the two are compared at the
planner's mean. Both averaged over the episodes (100). A planner episode that has finished keeps
its final value in the mean (it has returned its grasp). The main axes show the first 5000
evaluations, where the paper's figure lives; an inset shows the whole range on a log axis, out to
the longest planner episode, and a dotted line marks the planner's mean evaluation count. Writes OUT/fig7.png, OUT/fig7.csv (the two mean curves per object, and the
fraction of planner episodes still running) and OUT/fig7_summary.csv (equal-evaluation comparison).
With fidelity.json, the same under the best-supported reading (planner and sampler on its meshes
and Q convention): OUT/fig7_best.png, fig7_best.csv, fig7_best_summary.csv.
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402
import pipeline as pl  # noqa: E402

FIG7_OBJECTS = ["joystick", "teapot"]
SAMPLER_EVALUATIONS = 5000  # the paper's sampler (Sec. V-A), and the main axes' range
QUICK_SAMPLER_EVALUATIONS = 1000


def sampler_evaluations(args, planner):
    """At least the paper's 5000 and the planner's mean evaluation count (rounded up to 1000)."""
    least = QUICK_SAMPLER_EVALUATIONS if args.quick else SAMPLER_EVALUATIONS
    mean = sum(r["evaluations"] for r in planner) / len(planner)
    return max(least, 1000 * -(-int(mean) // 1000))


def planner_records(args, obj):
    """The Tables II-IV episodes, whose records carry their curves (pipeline.RECORD)."""
    return pl.main_episodes(args, obj)


def sampler_records(args, obj, evaluations):
    settings = pl.sampler_settings(args, obj, evaluations=evaluations, **pl.calibrated(args))
    return pl.episodes(args, "sample", settings, args.episodes, label="fig7 sampler %s" % obj)


POLISHED_EPISODES = 20


def polished_records(args, obj):
    """The planner with --polish (its first POLISHED_EPISODES seeds). The curve runs restart by
    restart, each restart's walk followed by its polish's evaluations (the screen, and for the best
    3 the polish on), though the polish runs once every walk has ended."""
    settings = pl.main_settings(args, obj, polish=True)
    return pl.episodes(args, "plan", settings, min(args.episodes, POLISHED_EPISODES),
                       label="fig7 planner + polish %s" % obj)


def best_planner_records(args, obj):
    """The best reading's Tables II-IV episodes (Table II's), with their curves."""
    return pl.best_episodes(args, obj)


def best_sampler_records(args, obj, evaluations):
    settings = pl.best_sampler_settings(args, obj, evaluations)
    return pl.episodes(args, "sample", settings, args.episodes, label="fig7 best sampler %s" % obj)


def mean_curves(records, indices):
    """Mean best-so-far after e = indices + 1 evaluations (finished curves held) and the share
    of episodes still running there; indices: sorted 0-based evaluation indices."""
    import numpy as np
    curves = np.empty((len(records), len(indices)))
    running = np.zeros(len(indices))
    for i, record in enumerate(records):
        curves[i] = pl.curve_at(record, indices)
        running += indices < pl.curve_length(record)
    return curves.mean(axis=0), running / len(records)


def summarise(args, obj, planner, sampler):
    """The equal-evaluation comparison behind claim (4)."""
    import numpy as np
    p_evals = np.array([r["evaluations"] for r in planner], dtype=float)
    p_final = np.array([r["q"] for r in planner], dtype=float)
    s_length = max(pl.curve_length(r) for r in sampler)
    s_curves = np.array([pl.curve_at(r, np.arange(s_length)) for r in sampler])
    s_mean = s_curves.mean(axis=0)
    at_mean = int(round(p_evals.mean()))
    at = min(at_mean, s_mean.size)
    # Per planner episode: the sampler's mean best-so-far after the same number of evaluations.
    matched = [s_mean[min(int(e), s_mean.size) - 1] for e in p_evals]
    wins = sum(1 for q, e in zip(p_final, p_evals)
               if q > s_curves[:, min(int(e), s_mean.size) - 1].mean())
    return {"object": obj, "episodes": len(planner),
            "planner_mean_evaluations": float(p_evals.mean()),
            "planner_std_evaluations": float(p_evals.std(ddof=1)) if len(p_evals) > 1 else None,
            "planner_mean_q": float(p_final.mean()),
            "sampler_mean_q_at_planner_mean_evaluations": float(s_mean[at - 1]),
            "sampler_mean_q_matched_per_episode": float(np.mean(matched)),
            "sampler_evaluations": int(s_mean.size),
            "sampler_mean_q_at_end": float(s_mean[-1]),
            "planner_episodes_above_sampler_mean_at_equal_evaluations": wins,
            "gap_at_planner_mean_evaluations": float(p_final.mean() - s_mean[at - 1]),
            "gap_vs_sampler_end": float(p_final.mean() - s_mean[-1])}


def write(args):
    # Every sampler and polished run at once (pipeline.prefetch); the planner's are Table II's.
    best = pl.best_reading(args)
    jobs = []
    for obj in FIG7_OBJECTS:
        evaluations = sampler_evaluations(args, planner_records(args, obj))
        jobs += [{"experiment": "sample", "count": args.episodes,
                  "settings": pl.sampler_settings(args, obj, evaluations=evaluations,
                                                  **pl.calibrated(args))},
                 {"experiment": "plan", "count": min(args.episodes, POLISHED_EPISODES),
                  "settings": pl.main_settings(args, obj, polish=True)}]
        if best:
            evaluations = sampler_evaluations(args, best_planner_records(args, obj))
            jobs.append({"experiment": "sample", "count": args.episodes,
                         "settings": pl.best_sampler_settings(args, obj, evaluations)})
    pl.prefetch(args, jobs)
    draw(args, "fig7", planner_records, sampler_records, "planner (K 100, R 10)",
         "Fig. 7: planner vs random sampler at equal evaluations", polished_of=polished_records)
    # The best reading's planner averages about 10^5 evaluations (a heavy tail), so its CSV
    # keeps every evaluation only over the paper's axis, then about 4000 rows.
    best = pl.best_reading(args)
    if best:
        draw(args, "fig7_best", best_planner_records, best_sampler_records,
             "planner, best reading", "Fig. 7 under the best-supported reading (%s)"
             % " ".join(best["cli_options"]), dense=SAMPLER_EVALUATIONS, thin=4000)


def draw(args, name, planner_of, sampler_of, planner_label, title, dense=None, thin=None,
         polished_of=None):
    """OUT/NAME.png, NAME.csv and NAME_summary.csv of the planner and sampler episodes; the CSV
    has every evaluation up to `dense` (default: the sampler's range), then every 50th (with
    `thin`: about `thin` rows over the whole tail)."""
    plt = common.matplotlib_pyplot()
    import numpy as np
    data, n_samp = {}, {}
    for obj in FIG7_OBJECTS:
        planner = planner_of(args, obj)
        n_samp[obj] = sampler_evaluations(args, planner)
        data[obj] = (planner, sampler_of(args, obj, n_samp[obj]))
    polished = {obj: polished_of(args, obj) for obj in FIG7_OBJECTS} if polished_of else {}
    longest = max(pl.curve_length(r) for obj in FIG7_OBJECTS for r in data[obj][0])
    if polished:
        longest = max([longest] + [pl.curve_length(r) for v in polished.values() for r in v])
    length = max([longest] + list(n_samp.values()))
    # Every evaluation up to the sampler's range (the paper's x axis), then every 50th: the long
    # tail of the planner's slowest episodes would otherwise make the file megabytes. The curves
    # are computed at those evaluations only, and at each curve's last one (the figure's top).
    dense = dense or max(n_samp.values())
    step = 50 if thin is None else max(50, length // thin)
    e = np.arange(length, dtype=np.int64)
    kept = e[(e < dense) | ((e + 1) % step == 0) | (e == length - 1)]
    ends = {pl.curve_length(r) - 1 for obj in FIG7_OBJECTS for r in data[obj][0]}
    ends |= {n - 1 for n in n_samp.values()}
    if polished:
        ends |= {pl.curve_length(r) - 1 for v in polished.values() for r in v}
    at = np.union1d(kept, np.array(sorted(ends), dtype=np.int64))
    columns, header, summaries = [], ["evaluations"], []
    columns_polished, header_polished = [], []
    for obj in FIG7_OBJECTS:
        planner, sampler = data[obj]
        p_mean, p_running = mean_curves(planner, at)
        p_len = max(pl.curve_length(r) for r in planner)
        p_mean[at >= p_len] = np.nan
        s_mean, _ = mean_curves(sampler, at)
        s_mean[at >= n_samp[obj]] = np.nan
        columns += [p_mean, s_mean, p_running]
        header += ["%s_planner_mean_q" % obj, "%s_sampler_mean_q" % obj,
                   "%s_planner_running_fraction" % obj]
        if polished:
            c_mean, _ = mean_curves(polished[obj], at)
            c_mean[at >= max(pl.curve_length(r) for r in polished[obj])] = np.nan
            polished[obj] = (polished[obj], c_mean)
            columns_polished.append(c_mean)
            header_polished.append("%s_planner_polish_mean_q" % obj)
        summaries.append(summarise(args, obj, planner, sampler))
    rows_at = np.isin(at, kept)
    rows = [[int(e) + 1] + [float(c[k]) for c in columns + columns_polished]
            for k, e in enumerate(at) if rows_at[k]]
    common.write_csv(os.path.join(args.out_dir, name + ".csv"), header + header_polished, rows)
    keys = list(summaries[0].keys())
    common.write_csv(os.path.join(args.out_dir, name + "_summary.csv"), keys,
                     [[s[k] for k in keys] for s in summaries])

    fig, axes = plt.subplots(1, len(FIG7_OBJECTS), figsize=(10, 4.2))
    x = at + 1
    window = min(SAMPLER_EVALUATIONS, length)
    for ax, obj, k in zip(axes, FIG7_OBJECTS, range(len(FIG7_OBJECTS))):
        p_mean, s_mean = columns[3 * k], columns[3 * k + 1]
        summary = summaries[k]
        mean_evals = summary["planner_mean_evaluations"]

        def draw(a, lw):
            a.plot(x, s_mean, color="blue", linewidth=lw, label="random sampler")
            a.plot(x, p_mean, color="red", linewidth=lw, label=planner_label)
            if polished:
                a.plot(x, polished[obj][1], color="green", linewidth=lw,
                       label="planner + polish (%d trials)" % len(polished[obj][0]))
            a.axvline(mean_evals, color="red", linestyle=":", linewidth=0.9,
                      label="planner mean evaluations (%.0f)" % mean_evals)

        draw(ax, 1.3)
        # Every evaluation below the window is in `at` (dense >= the window).
        inside = at < window
        shown = np.concatenate([p_mean[inside][np.isfinite(p_mean[inside])],
                                s_mean[inside][np.isfinite(s_mean[inside])]])
        lo = max(np.percentile(shown, 1), 0.0)
        hi = np.nanmax(np.concatenate([p_mean, s_mean] + ([polished[obj][1]] if polished else [])))
        ax.set_ylim(lo - 0.05 * (hi - lo), hi + 0.45 * (hi - lo))
        ax.set_xlim(0, window)
        ax.set_title(common.DISPLAY_NAMES[obj])
        ax.set_xlabel("grasp evaluations")
        ax.set_ylabel("mean best-so-far Q (%d trials)" % args.episodes)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="lower right")
        # The whole range, on a log axis: the planner's slow episodes and the sampler's end.
        inset = ax.inset_axes([0.42, 0.64, 0.55, 0.33])
        draw(inset, 1.0)
        inset.set_xscale("log")
        inset.set_xlim(1, length)
        inset.set_ylim(lo - 0.05 * (hi - lo), hi + 0.05 * (hi - lo))
        inset.tick_params(labelsize=6)
        inset.set_title("all %d evaluations (log)" % length, fontsize=6, pad=2)
        inset.grid(alpha=0.3)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    common.save_figure(fig, os.path.join(args.out_dir, name + ".png"))
    plt.close(fig)


if __name__ == "__main__":
    pl.run_target("fig7", write, __doc__)
