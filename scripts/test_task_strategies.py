"""What scripted strategies earn on a map (``obelisk.tasks.strategies``): the best final cell
of each family, mean and s.e. of a trial's reward, then one JSON line.

    python scripts/test_task_strategies.py --envs 1000 --seed 1
    python scripts/test_task_strategies.py --task-file docs/tasks/test_v1.txt
"""

from obelisk.tasks.strategies import main

if __name__ == "__main__":
    main()
