# @package _global_
# experiment=research/strip_room_twins with ten of the pool's twenty slots new strip rooms every episode and
# the other ten the paper's ten starting tasks, kept (curriculum.fresh_tasks=10, keep_starting=10). With
# strip rooms in every slot the shipped agent found no fruit behind their walls, and its policy went to
# uniform within 100 episodes (docs/results.md, section "Strip rooms in every slot"): with no fruit found,
# the entropy bonus was the one steady pull on it. Here the starting tasks keep paying, and keep the
# skills the test task needs, so the question is whether digging behind a wall
# across the map is learnt beside the paper's skills, and what it then does on the angels family and the
# test task, where those skills meet. Not test-derived: the paper's ten starting tasks and strip rooms, no
# strip room with a benchmark layout's or the test map's walls (tests/test_strips.py).
# Checkpoint rule, fixed before the run: the last episode's weights at 1500, then at 3000 whatever 1500
# shows, under the rule of docs/results.md's section "Strip rooms beside the paper's starting tasks".
#   python run.py experiment=research/strip_room_twins_half stage=train_agent \
#       train.init_agent=checkpoints/cpu/agent.pt hydra.run.dir=<d>
defaults:
  - /experiment/research/strip_room_twins
curriculum:
  keep_starting: 10
  fresh_tasks: 10
