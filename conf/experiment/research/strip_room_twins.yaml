# @package _global_
# experiment=zero_shot with every one of the pool's twenty slots a new strip room every episode
# (curriculum.fresh_tasks=20, keep_starting=0, fresh_kind=strip_room_twins, obelisk/tasks/strips.py): rooms
# behind a stone wall across the map, as on the angels family's maps, one of them fruit (a poison in a
# quarter of the maps, curriculum.room_poison=0.25), each with one diggable door, the agent one to three
# steps from a doorstep, its killers beside it. With strip rooms in a third of the slots
# (research/orchard_strip_room_angel_twins) the family's rooms were still not dug in 2000 episodes, in
# imagination or for real (docs/results.md). Orchards were learnt only when they filled the pool
# (research/drawn_orchard_twins); here strip rooms fill it: is digging behind a wall across the map learnt,
# and does it carry over to the family's walls, when it is all that pays?
# Run warm-started from the shipped agent (train.init_agent=checkpoints/cpu/agent.pt: weights only, a fresh
# optimiser and pool), which learnt dig_to_trees among the paper's ten starting tasks. Not test-derived: no
# strip room has a benchmark layout's or the test map's walls, in any symmetry (tests/test_strips.py), and
# its elements are dig_to_trees's.
# Checkpoint rule, fixed before the run: the last episode's weights at 1500, then at 3000 whatever 1500
# shows, under the rule of docs/results.md's section "Strip rooms in every slot".
#   python run.py experiment=research/strip_room_twins stage=train_agent \
#       train.init_agent=checkpoints/cpu/agent.pt hydra.run.dir=<d>
defaults:
  - /experiment/zero_shot
curriculum:
  keep_starting: 0
  fresh_tasks: 20
  fresh_kind: strip_room_twins
  room_poison: 0.25
