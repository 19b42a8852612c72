# @package _global_
# experiment=research/drawn_orchard_twins with half of its twenty fresh slots drawn as doorstep rooms
# instead of open orchards (curriculum.fresh_kind=orchard_room_twins; obelisk/tasks/orchards.py): a porous
# room of fruit trees, the agent beside a door and its killers beside it, the fruit paying 1 or costing 1 at
# even odds. On open orchards the agent learns to taste in imagination and eat by the taste, on orchards it
# never saw (docs/results.md); the paper's test asks for the same use of an outcome reached only by acting
# through a door. Here the taste is behind one: the question is whether the use then reaches through it.
# Run warm-started from research/drawn_orchard_twins at 3000 (train.init_agent: weights only, a fresh
# optimiser and pool). Not test-derived: fruit trees, stone, diggable and killers only, nothing built from a
# test, benchmark or probe map (tests/test_research_recipes.py).
# Checkpoint rule, fixed before the run: the last episode's weights at 1500 and then, whatever 1500 shows,
# at 3000 (resume=true train.episodes=3000), each reported by
# scripts/unseen_orchards.py --kind doorstep (50 rooms of --map-seed 1, 1000 envs) under the rule of
# docs/results.md's section "Orchard rooms: a taste behind a door".
#   python run.py experiment=research/orchard_room_twins stage=train_agent \
#       train.init_agent=<drawn_orchard_twins run>/agent_training.pt
defaults:
  - /experiment/research/drawn_orchard_twins
curriculum:
  fresh_kind: orchard_room_twins
