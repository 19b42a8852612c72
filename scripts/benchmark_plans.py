"""What each benchmark family's scripted plans earn on its maps, under the real random dynamics
(``obelisk.tasks.families.scoring``): per layout, each plan's mean trial reward and solved share, the
intended plan's smallest margin over the best alternative; then one JSON line.

    python scripts/benchmark_plans.py                              # every family, both splits
    python scripts/benchmark_plans.py --family pen --split test --replicas 256 --all-symmetries
"""

import argparse
import json
from collections import defaultdict

from obelisk.tasks.families.family import SPLITS
from obelisk.tasks.families.scoring import family_scores, sample
from obelisk.tasks.families.suite import FAMILIES, get_family


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--family", action="append", help="a family (repeatable; default: all)")
    parser.add_argument("--split", choices=SPLITS, action="append", help="default: both")
    parser.add_argument("--replicas", type=int, default=128)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--all-symmetries", action="store_true", help="every map, not one symmetry of each")
    args = parser.parse_args(argv)
    try:
        families = [get_family(name) for name in args.family or FAMILIES]
    except ValueError as err:
        parser.error(str(err))
    out = {}
    for family in families:
        for split in args.split or SPLITS:
            maps = family.split(split)
            scores = family_scores(family, maps if args.all_symmetries else sample(maps), args.replicas, seed=args.seed)
            by_layout = defaultdict(list)
            for s in scores:
                by_layout[s["layout"]].append(s)
            print(
                f"\n{family.name} ({'+'.join(family.withheld)}), {split}: intended {family.intended}, "
                f"margin {family.margin}"
            )
            for layout, rows in by_layout.items():
                means = {p: sum(r["plans"][p]["mean"] for r in rows) / len(rows) for p in rows[0]["plans"]}
                worst = min(rows, key=lambda r: r["margin"])
                flag = " (contested)" if layout in family.contested else ""
                print(
                    f"  {layout:<18} "
                    + " ".join(f"{p}={v:6.2f}" for p, v in means.items())
                    + f"  min margin {worst['margin']:6.2f} vs {worst['best_alternative']}{flag}"
                )
            fair = [s["margin"] for s in scores if s["layout"] not in family.contested]
            out[f"{family.name}/{split}"] = {
                "maps": len(scores),
                "min_margin": round(min(fair), 3),
                "mean_margin": round(sum(fair) / len(fair), 3),
            }
    print(json.dumps({"replicas": args.replicas, "seed": args.seed, "margins": out}))


if __name__ == "__main__":
    main()
