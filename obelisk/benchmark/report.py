"""The benchmark's ``results.md`` and ``benchmark.png``, from ``stage.run_family``'s results."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

MAIN = ("simulator", "blank", "blind", "none")


def _rows(result: dict) -> list[tuple[str, dict]]:
    """``(label, summary)`` per condition: simulator and the three controls, then the causal test's values."""
    rows = [(c, result[c]) for c in MAIN]
    key = result["causal"]["key_event"]
    rows += [(f"simulator, {key}={v}", r) for v, r in result["causal"].items() if v != "key_event"][1:]
    return rows


def results_markdown(results: dict, meta: dict) -> str:
    """One section per family: conditions, thinking value, causal test, solved per symmetry and layout."""
    lines = [
        "# Novelty benchmark",
        "",
        (
            f"`{meta['command']}` at commit `{meta['git_commit']}`, seed {meta['seed']}, "
            f"eval.n_envs={meta['n_envs']}, agent `{meta['agent_checkpoint']}`."
        ),
        "",
    ]
    for name, r in results.items():
        lines += [
            f"## {name}: {' + '.join(r['withheld'])}",
            "",
            (
                f"{r['description']}. Split {r['split']}: "
                f"{r['n_maps']} maps, {r['simulator']['n_envs']} envs a condition."
            ),
            "",
            "| condition | real-trial reward ± s.e. | solved ± s.e. |",
            "|---|---|---|",
        ]
        for label, s in _rows(r):
            lines.append(
                f"| {label} | {s['reward']:.3f} ± {s['reward_se']:.3f} | {s['solved']:.3f} ± {s['solved_se']:.3f} |"
            )
        lines += [
            "",
            (
                f"Thinking value (simulator - best of blank and none): "
                f"**{r['thinking_value']:+.3f} ± {r['thinking_value_se']:.3f}**; strict value (- best of blank, "
                f"blind and none): {r['strict_value']:+.3f} ± {r['strict_value_se']:.3f}"
            ),
            "",
        ]
        for group in ("by_symmetry", "by_layout"):
            cells = " | ".join(f"{k} {v:.3f}" for k, v in r[group].items())
            lines.append(f"Solved after simulator thinking, {group.replace('_', ' ')}: {cells}  ")
        lines.append("")
    return "\n".join(lines) + "\n"


def plot_benchmark(results: dict, path: str) -> str:
    """Reward and solved share per family, one bar per condition (causal values included)."""
    fig, (ax_reward, ax_solved) = plt.subplots(1, 2, figsize=(11, 3.8))
    names = list(results)
    labels = [label for label, _ in _rows(results[names[0]])] if names else []
    n = max(len(_rows(r)) for r in results.values()) if names else 1
    width = 0.8 / n
    for i, name in enumerate(names):
        for j, (label, s) in enumerate(_rows(results[name])):
            x = i + (j - (n - 1) / 2) * width
            color = f"C{j}"
            legend = label if j < len(MAIN) else ("key event at 0" if j == len(MAIN) else "key event negative")
            ax_reward.bar(x, s["reward"], width, yerr=s["reward_se"], color=color, label=legend if i == 0 else None)
            ax_solved.bar(x, s["solved"], width, yerr=s["solved_se"], color=color)
    for ax, title in ((ax_reward, "real-trial reward"), (ax_solved, "solved")):
        ax.set_xticks(range(len(names)), names)
        ax.set_title(title)
    ax_solved.set_ylim(0, 1)
    if labels:
        ax_reward.legend(fontsize=7)
    fig.suptitle("Novelty benchmark (causal bars: the key event's imagined reward)")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path
