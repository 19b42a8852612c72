"""The paper's figures, drawn with matplotlib (Agg: no display needed)."""

import csv
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def plot_trials(results: list[dict], path: str, title: str = "Test task") -> str:
    """Figures 5/A1/A2: P(angel door broken) and true reward per trial, one bar group per result."""
    fig, (ax_door, ax_reward) = plt.subplots(1, 2, figsize=(9, 3.4))
    width = 0.8 / max(1, len(results))
    for i, result in enumerate(results):
        trials = range(1, len(result["trial_reward"]) + 1)
        xs = [t + (i - (len(results) - 1) / 2) * width for t in trials]
        if result.get("door_open") is not None:
            ax_door.bar(xs, result["door_open"], width, label=result["thinking"])
        ax_reward.bar(xs, result["trial_reward"], width, label=result["thinking"])
    n = max(len(r["trial_reward"]) for r in results)
    for ax, label in ((ax_door, "P(angel door broken)"), (ax_reward, "mean true reward")):
        ax.set_xticks(range(1, n + 1), [f"{t}" + (" (real)" if t == n else "") for t in range(1, n + 1)])
        ax.set_xlabel("trial")
        ax.set_ylabel(label)
    ax_door.set_ylim(0, 1)
    if any(r.get("door_open") is not None for r in results):
        ax_door.legend(fontsize=8)
    else:  # maps without an angel door (a training pool, most task files)
        ax_door.text(0.5, 0.5, "no angel door on this map", ha="center", transform=ax_door.transAxes)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def read_scalar(csv_root: str, key: str) -> tuple[list[int], list[float]]:
    """A scalar logged by TorchRL's CSVLogger (``<root>/scalars/<key>.csv``: ``step,value`` rows)."""
    steps, values = [], []
    path = os.path.join(csv_root, "scalars", key + ".csv")
    if os.path.exists(path):
        with open(path) as f:
            for row in csv.reader(f):
                steps.append(int(float(row[0])))
                values.append(float(row[1]))
    return steps, values


def plot_training_curve(csv_root: str, path: str, pretrain_episodes: int | None = None) -> str:
    """Figure 4: the reward of trial 1 (thinking) and the last trial (real) over training, on the
    validation maps of the paper's family (``obelisk.train.metrics``: training never sees a test map)."""
    fig, ax = plt.subplots(figsize=(6, 3.4))
    for key, label in (
        ("eval/trial1_reward", "trial 1 (first thinking trial)"),
        ("eval/trial4_reward", "trial 4 (real)"),
        ("eval/blank_real_reward", "trial 4 after blank thinking"),
    ):
        steps, values = read_scalar(csv_root, key)
        if steps:  # runs before the blank evaluation existed have no such log
            ax.plot(steps, values, label=label, linestyle=":" if "blank" in key else "-")
    if pretrain_episodes:
        ax.axvspan(0, pretrain_episodes, color="0.9", label="pre-training")
    ax.set_xlabel("episode")
    ax.set_ylabel("reward, validation maps")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


# One colour per cell code (empty, agent, zombie, cow, angel, stone, diggable, pickable,
# killer, fruit tree, empty tree).
CELL_COLOURS = [
    "#ffffff",
    "#1f77b4",
    "#2ca02c",
    "#8c564b",
    "#e377c2",
    "#7f7f7f",
    "#c49c94",
    "#bcbd22",
    "#d62728",
    "#17becf",
    "#9edae5",
]


def animate_trials(recorder, n_thinking: int, path: str, fps: int = 3) -> str:
    """An animated GIF: trials side by side; imagined trials show imagination (top) and truth (bottom)."""
    from matplotlib.animation import FuncAnimation, PillowWriter
    from matplotlib.colors import ListedColormap

    cmap = ListedColormap(CELL_COLOURS)
    n_trials = len(recorder.seen)
    fig, axes = plt.subplots(2, n_trials, figsize=(2.2 * n_trials, 4.6), squeeze=False)
    images = []
    for k in range(n_trials):
        for row, source in enumerate((recorder.seen, recorder.true)):
            ax = axes[row][k]
            ax.set_xticks([])
            ax.set_yticks([])
            visible = row == 0 or k < n_thinking
            ax.set_visible(visible)
            images.append(ax.imshow(source[k][0], cmap=cmap, vmin=0, vmax=len(CELL_COLOURS) - 1))
        kind = "imagined" if k < n_thinking else "real"
        axes[0][k].set_title(f"trial {k + 1} ({kind})\nreward {recorder.reward_seen[k]:.1f}", fontsize=8)
        if k < n_thinking:
            axes[1][k].set_title(f"truth: reward {recorder.reward_true[k]:.1f}", fontsize=8)
    from matplotlib.patches import Patch

    from obelisk.env.cells import NAMES

    legend = [Patch(color=CELL_COLOURS[code], label=name.replace("_", " ")) for code, name in NAMES.items()]
    fig.legend(handles=legend, loc="lower center", ncol=5, fontsize=7, frameon=False)
    fig.subplots_adjust(bottom=0.16)
    n_frames = len(recorder.seen[0])

    def draw(step):
        for k in range(n_trials):
            images[2 * k].set_data(recorder.seen[k][step])
            images[2 * k + 1].set_data(recorder.true[k][step])
        fig.suptitle(f"step {step}", fontsize=9)
        return images

    animation = FuncAnimation(fig, draw, frames=n_frames, blit=False)
    animation.save(path, writer=PillowWriter(fps=fps))
    plt.close(fig)
    return path
