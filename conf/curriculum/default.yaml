# The evolving task pool (obelisk.curriculum.TaskPool; the paper's "Agent structure and training").
# Build it with hydra.utils.instantiate(cfg.curriculum, seed=cfg.seed), or read the keys.
_target_: obelisk.curriculum.TaskPool
n_tasks: 100            # tasks in the pool; the batch is n_tasks x replicas (paper: 100 x 50 = 5000)
replicas: 50
pretrain_episodes: 1000 # episodes on the 10 starting tasks (tiled) before any generation
# The paper says only "periodically". Each event costs one extra episode on the candidates,
# so every 10 episodes is a 10% overhead, and replacing 10% of the pool per event turns the
# pool over on the scale of ~100 episodes: slow, as the paper says, next to 1000 of pre-training.
generate_every: 10
replace_fraction: 0.1   # lowest-scoring share of the pool replaced by the best candidates
withheld: [zombie, angel, killer]  # never all together in a training task (the test task holds them)
# The task score is last-trial reward minus this baseline. first_trial (the paper): the first
# thinking trial. blank: the real trial after blank thinking trials (one extra episode per
# generation event for the candidates and one for the pool), so the score measures what the
# imagined trials are worth; docs/findings.md shows why first_trial misleads at our scale.
baseline: first_trial
keep_starting: 0       # first slots (the starting tasks) never replaced; 0 = the paper: all can go
starting_tasks: null   # names from obelisk/tasks/library.py and development.py, tiled into the pool; null: the default 10
# Mirror each training env's task left-right with p 0.5, drawn anew every episode (b79acbe;
# not in the paper, which flips the test task only). The test task is flipped at evaluation, and
# nearly every starting task has one orientation: an agent trained without this opened the
# unflipped test task's angel door in 0.687 of the envs and the mirrored one's in 0.001.
random_flip: false
# The last fresh_tasks slots hold new tasks every training episode, from pre-training on; no
# generation event replaces them. Not in the paper: on its fixed starting maps a skill can be a
# habit of one map (docs/results.md).
fresh_tasks: 0
fresh_kind: random     # the generator's random tasks, fruit_rooms (trees behind a diggable door, obelisk/tasks/rooms.py), porous_rooms (the same, each wall cell a door at even odds), doorstep_rooms (porous, the agent beside a door), door_rows (dig_to_trees drawn anew), orchard_twins (open orchards, each fruit or poison, obelisk/tasks/orchards.py), orchard_room_twins (half of those, half doorstep rooms so twinned), orchard_room_angel_twins (thirds: orchards, doorstep rooms, angel rooms behind pickable doors, obelisk/tasks/angel_rooms.py) orchard_room_open_angel_twins (the same, the angel rooms' doors taken away), orchard_strip_room_angel_twins (the same thirds, strip rooms for the doorstep rooms: rooms behind a wall across the map, obelisk/tasks/strips.py), orchard_doorstep_strip_twins (half orchards, half strip rooms with the agent on the fruit room's doorstep), orchard_porous_strip_twins (the same, the fruit room's front diggable cell by cell at even odds), orchard_strip_twins (the same, the agent one to three steps from a doorstep) or strip_room_twins (every slot a strip room, fruit or poison)
fresh_rooms: 0.5       # the probability that a fresh random task has rooms
room_poison: 0.5       # the probability that a room twin's fruit is a poison (orchard_room_twins, the three orchard_*strip_twins, strip_room_twins and the three angel-room kinds)
room_curse: 0.5        # the probability that an angel room's angel kills cost (the three angel-room kinds)
room_curse_scale: -2.0 # a cursed angel room's angel_kill_scale, below 0: -2, each kill costs twice what it pays elsewhere
room_zombies: [2, 4]   # the fewest and most zombies outside an angel room (the three angel-room kinds)
