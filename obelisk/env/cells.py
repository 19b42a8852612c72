"""Cell codes and the observation layout, documented once.

A world is a ``[B, 9, 9]`` uint8 grid of cell codes, the block the agent
carries (a cell code, 0 for none) and a per-cell regrow timer for empty trees.

Binary observation (``binary_obs``, what a world model predicts), 816 values:

====================  =======  =========================================
slice                 size     content
====================  =======  =========================================
``[0, 810)``          10 x 81  one-hot plane per cell code 1..10
                               (agent, zombie, cow, angel, stone, diggable,
                               pickable, killer, fruit tree, empty tree),
                               each plane row-major (index row * 9 + col)
``[810, 816)``        6        carried block, one-hot over the 6 block
                               types in the order above (stone .. empty tree)
====================  =======  =========================================

Agent input (``observation``, the paper's 837), float32:

====================  =====  ==============================================
``[0, 816)``          816    the binary observation above
``816``               1      previous step's reward
``[817, 826)``        9      previous action, one-hot
``826``               1      time fraction (step / episode length)
``827``               1      last-trial flag (1 in the real trial)
``828``               1      end-of-trial flag (1 on the observation before a trial's last action)
``[829, 837)``        8      unused, always 0 (the paper's "unused inputs")
====================  =====  ==============================================

With ``thinking.reveal_real_trial=false``, the imagined trials show the time fraction and the
last-trial flag of the real trial's same step (``obelisk.thinking.ThinkingEnv.shown_step``).
"""

from obelisk.choices import CELL_NAMES

SIZE = 9
N_CELLS = SIZE * SIZE

EMPTY, AGENT, ZOMBIE, COW, ANGEL = 0, 1, 2, 3, 4
STONE, DIGGABLE, PICKABLE, KILLER, TREE, EMPTY_TREE = 5, 6, 7, 8, 9, 10
N_CODES = 11

CHARACTERS = (AGENT, ZOMBIE, COW, ANGEL)
MOBS = (ZOMBIE, COW, ANGEL)
BLOCKS = (STONE, DIGGABLE, PICKABLE, KILLER, TREE, EMPTY_TREE)
NAMES = dict(enumerate(CELL_NAMES, start=AGENT))  # {AGENT: "agent", ..., EMPTY_TREE: "empty_tree"}
CODE_OF = {name: code for code, name in NAMES.items()}
# Everything a dropped killer destroys: all non-empty codes but stone (the agent is never a target).
KILLABLE = (ZOMBIE, COW, ANGEL, DIGGABLE, PICKABLE, KILLER, TREE, EMPTY_TREE)

# Actions: 0 no-op, 1-4 move up/down/left/right, 5-8 drop up/down/left/right.
N_ACTIONS = 9
NOOP, UP, DOWN, LEFT, RIGHT = 0, 1, 2, 3, 4
ACTION_DR = (0, -1, 1, 0, 0, -1, 1, 0, 0)
ACTION_DC = (0, 0, 0, -1, 1, 0, 0, -1, 1)

N_PLANES = N_CODES - 1
BINARY_SIZE = N_PLANES * N_CELLS + len(BLOCKS)  # 816
CARRIED_SLICE = slice(N_PLANES * N_CELLS, BINARY_SIZE)
PREV_REWARD = BINARY_SIZE
PREV_ACTION = slice(BINARY_SIZE + 1, BINARY_SIZE + 1 + N_ACTIONS)
TIME_FRACTION = PREV_ACTION.stop
LAST_TRIAL = TIME_FRACTION + 1
END_OF_TRIAL = TIME_FRACTION + 2
OBS_SIZE = 837
