"""Fig. 5: Q of each episode (100 episodes) for the joystick and the teapot.

The episodes are those of the Tables II-IV experiment (cached, shared). Writes OUT/fig5.png and
OUT/fig5.csv (episode, seed, Q per object). The paper's mean +- std (Table II) is drawn as a
dashed line and band for reference; the paper's figure itself shows only its points. With
fidelity.json, also OUT/fig5_best.png|csv under the best-supported reading.
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402
import pipeline as pl  # noqa: E402

FIG5_OBJECTS = ["joystick", "teapot"]


def write(args):
    data = {obj: pl.main_episodes(args, obj) for obj in FIG5_OBJECTS}
    draw(args, data, "fig5", "Fig. 5: performance on the joystick and teapot objects (%d episodes)"
         % args.episodes)
    if pl.best_reading(args):
        best = {obj: pl.best_episodes(args, obj) for obj in FIG5_OBJECTS}
        draw(args, best, "fig5_best", "Fig. 5 under the best-supported reading (%s), %d episodes"
             % (" ".join(pl.best_reading(args)["cli_options"]), args.episodes))


def draw(args, data, name, title):
    """OUT/NAME.png and OUT/NAME.csv of the episodes data {object: records}."""
    plt = common.matplotlib_pyplot()
    paper = common.paper_values(args.root)["table2"]["rows"]
    rows = []
    for index in range(args.episodes):
        rows.append([index + 1, data[FIG5_OBJECTS[0]][index]["seed"]]
                    + [data[obj][index]["q"] for obj in FIG5_OBJECTS])
    common.write_csv(os.path.join(args.out_dir, name + ".csv"),
                     ["episode", "seed"] + ["q_" + obj for obj in FIG5_OBJECTS], rows)

    fig, axes = plt.subplots(1, len(FIG5_OBJECTS), figsize=(10, 3.6), sharey=False)
    for ax, obj in zip(axes, FIG5_OBJECTS):
        q = [r["q"] for r in data[obj]]
        x = list(range(1, len(q) + 1))
        ax.plot(x, q, "-o", color="tab:red", markersize=3, linewidth=0.8, label="ours")
        m, s = pl.mean(q), pl.std(q)
        ax.axhline(m, color="tab:red", linewidth=0.8, alpha=0.6)
        pm, ps = paper[obj]["mean_q"], paper[obj]["std_q"]
        ax.axhline(pm, color="0.3", linestyle="--", linewidth=1.0,
                   label="paper mean %.4f (Table II)" % pm)
        ax.axhspan(pm - ps, pm + ps, color="0.5", alpha=0.15, label="paper mean $\\pm$ std")
        ax.set_title("%s: mean %.4f, std %.4f" % (common.DISPLAY_NAMES[obj], m, s))
        ax.set_xlabel("episode")
        ax.set_ylabel("Q (best of R = 10 restarts)")
        ax.set_xlim(0, len(q) + 1)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="lower right")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    common.save_figure(fig, os.path.join(args.out_dir, name + ".png"))
    plt.close(fig)


if __name__ == "__main__":
    pl.run_target("fig5", write, __doc__)
