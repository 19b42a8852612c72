"""Tasks: initial configurations of the world, as ASCII maps."""

from obelisk.tasks.task import TEST_TASK_ASCII, Task, test_task

__all__ = ["TEST_TASK_ASCII", "Task", "test_task"]
