# @package _global_
# experiment=research/fresh_orchard_twins with every one of the pool's twenty slots a new orchard every
# episode (curriculum.fresh_tasks=20, keep_starting=0): open maps of 2-8 fruit trees and 0-6 stones on
# random cells, each one fruit or poison at even odds, which nothing on the map shows
# (obelisk/tasks/orchards.py). With five such slots among fifteen kept tasks the agent learnt no use of an
# imagined taste on any map in 4500 episodes (docs/results.md), while the kept tasks' rewards, ten times
# larger, drove most of the gradient. Here tasting in imagination is the only thing that pays beyond
# harvesting, on maps never seen twice: a positive control of whether an imagined outcome can be used on
# a new map at all. Not test-derived: fruit trees and stone only, nothing built from a test, benchmark or
# probe map (tests/test_research_recipes.py).
# Checkpoint rule, fixed before the run: the last episode's weights, at 1500 and then (whatever 1500 shows)
# at 3000, each reported by scripts/unseen_orchards.py (50 orchards of --map-seed 1, 1000 envs): the use
# carries over to new orchards if the poison twin's strict value (simulator minus the best of blank, blind
# and none) is above 0 with its 95% interval above 0, and the fruit twin's is not below 0 by such an
# interval; then by scripts/lookalike_transfer.py's hand-drawn maps under the same rule, and the test task.
#   python run.py experiment=research/drawn_orchard_twins stage=train_agent
defaults:
  - /experiment/research/fresh_orchard_twins
curriculum:
  keep_starting: 0
  fresh_tasks: 20
