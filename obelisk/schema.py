"""The config schema: dataclasses that type every key of ``conf/`` (no values: the yaml gives them).

``conf/config.yaml`` puts ``obelisk_schema`` (``ObeliskConfig``, registered in Hydra's
ConfigStore when this module is imported) first in its defaults list, so Hydra merges every
yaml and every override into these dataclasses: a wrong type or an unknown key fails at
composition. ``MISSING`` means "the yaml gives it". A new config key needs a field here.
"""

from dataclasses import dataclass, field, fields
from typing import Dict, List, Optional

from hydra.core.config_store import ConfigStore
from omegaconf import MISSING

from obelisk.choices import BINARISATIONS, CELL_NAMES, IMAGINATIONS, PLANS, TRAIN_THINKING_MODES


@dataclass
class RewardsConfig:
    zombie_killed: float = MISSING
    zombie_killed_by_angel: float = MISSING
    cow_killed: float = MISSING
    fruit: float = MISSING
    zombie_touch: float = MISSING


@dataclass
class DynamicsConfig:
    zombie_chase_p: float = MISSING
    regrow_steps: int = MISSING


@dataclass
class EnvConfig:
    rewards: RewardsConfig = field(default_factory=RewardsConfig)
    dynamics: DynamicsConfig = field(default_factory=DynamicsConfig)


@dataclass
class NetConfig:
    _target_: str = MISSING
    hidden_size: int = MISSING
    egocentric_radius: int = 0
    sparse_input: bool = True  # the LSTM's input product from the input's nonzero entries (agent/sparse.py)


@dataclass
class LossConfig:
    entropy_coeff: float = MISSING
    critic_coeff: float = MISSING
    advantage: str = MISSING
    gamma: float = MISSING
    lmbda: float = MISSING
    max_grad_norm: float = MISSING
    per_task_advantage: bool = False
    imagined_reward_coeff: float = 0.0
    imagined_entropy_scale: float = 1.0
    gradient: str = MISSING


@dataclass
class OptimConfig:
    # A new optimiser argument (weight_decay, betas...) needs a field here first.
    _target_: str = MISSING
    _partial_: bool = True
    lr: float = MISSING


@dataclass
class AgentConfig:
    net: NetConfig = field(default_factory=NetConfig)
    loss: LossConfig = field(default_factory=LossConfig)
    optim: OptimConfig = field(default_factory=OptimConfig)


@dataclass
class CurriculumConfig:
    _target_: str = MISSING
    n_tasks: int = MISSING
    replicas: int = MISSING
    pretrain_episodes: int = MISSING
    generate_every: int = MISSING
    replace_fraction: float = MISSING
    withheld: List[str] = MISSING
    baseline: str = MISSING
    keep_starting: int = 0
    starting_tasks: Optional[List[str]] = None
    warmup_episodes: int = 0
    warmup_tasks: Optional[List[str]] = None
    warmup_thinking: Optional[str] = None  # None: thinking.train_mode
    random_flip: bool = False  # mirror each training env's task left-right with p 0.5 (not in the paper)
    fresh_tasks: int = 0  # last pool slots redrawn from the generator every episode (not in the paper)
    fresh_rooms: float = 0.5  # the probability that a fresh random task has rooms
    fresh_kind: str = "random"  # what the fresh slots draw (choices.FRESH_KINDS)
    room_poison: float = 0.5  # the probability that a room twin's fruit is a poison (orchard_room_twins)
    room_curse: float = 0.5  # the probability that an angel room is cursed (orchard_room_angel_twins)
    room_curse_scale: float = -2.0  # a cursed angel room's angel_kill_scale, below 0 (tasks.angel_rooms.CURSE)
    room_zombies: List[int] = field(default_factory=lambda: [2, 4])  # fewest, most zombies (tasks.angel_rooms.ZOMBIES)


@dataclass
class ProbesConfig:
    """Research probes of what the imagined trials do to the real one (``obelisk.research.probes``);
    all off by default, and never in training. Each needs simulator thinking."""

    plan: Optional[str] = None  # the imagined trials take this scripted plan's actions (research.planned)
    hide: List[str] = field(default_factory=list)  # cells shown as empty while thinking
    decoy: bool = False  # imagine another task of the batch (``eval.modes=[decoy]`` sets it)

    def active(self) -> bool:
        return self.plan is not None or bool(self.hide) or self.decoy


@dataclass
class ThinkingConfig:
    """How an episode thinks: ``n_thinking_trials`` imagined trials of ``trial_steps``, then one real.

    Built from ``cfg.thinking`` by ``OmegaConf.to_object`` (which runs these checks) and passed
    whole to every imagination (``obelisk.thinking``, ``obelisk.episode.thinking_env``).

    >>> ThinkingConfig(mode="simulator").n_thinking_trials
    3
    >>> ThinkingConfig(binarise="round")
    Traceback (most recent call last):
    ...
    ValueError: thinking.binarise='round' is unknown; choose one of threshold, sample, counts, moves
    """

    mode: str = "worldmodel"  # the imagination at evaluation (choices.IMAGINATIONS)
    train_mode: str = "simulator"  # the imagination while training (the paper: the simulator)
    n_thinking_trials: int = 3
    trial_steps: int = 30
    # Rewards inside the imagination only (the paper's Table 2); None: as in the env.
    rewards: Dict[str, Optional[float]] = field(default_factory=lambda: {f.name: None for f in fields(RewardsConfig)})
    blank: bool = False  # imagined trials show all-zero observations (a control)
    # Rewards paid inside the imagination are shown to the agent as 0 (with blank: the blind control,
    # whose imagined trials tell nothing; blank alone still tells what the unseeing actions are paid).
    hide_imagined_rewards: bool = False
    # The agent input tells imagined from real trials (the last-trial flag, the time of episode),
    # as in the paper; false: each imagined trial is shown as the real trial's same step.
    reveal_real_trial: bool = True
    # World-model thinking: D's output to bits. moves (not in the paper): each imagined character
    # steps as D expects, by the simulator's move rule; threshold: bits above 0.5 (the paper).
    binarise: str = "moves"
    probes: ProbesConfig = field(default_factory=ProbesConfig)

    def __post_init__(self) -> None:
        for key, value, choices in (
            ("mode", self.mode, IMAGINATIONS),
            ("train_mode", self.train_mode, TRAIN_THINKING_MODES),
            ("binarise", self.binarise, BINARISATIONS),
            ("probes.plan", self.probes.plan, (None, *PLANS)),
        ):
            if value not in choices:
                raise ValueError(f"thinking.{key}={value!r} is unknown; choose one of {', '.join(map(str, choices))}")
        for key, value, low in (("n_thinking_trials", self.n_thinking_trials, 0), ("trial_steps", self.trial_steps, 1)):
            if not value >= low:
                raise ValueError(f"thinking.{key}={value} must be >= {low}")
        unknown = [name for name in self.probes.hide if name not in CELL_NAMES]
        if unknown:
            raise ValueError(
                f"thinking.probes.hide holds {', '.join(map(repr, unknown))}, not a cell; "
                f"choose from {', '.join(sorted(CELL_NAMES))}"
            )
        if self.probes.active() and self.mode != "simulator":
            raise ValueError(f"thinking.probes need thinking.mode=simulator, not {self.mode}")

    @property
    def thinks(self) -> bool:
        return self.mode != "none" and self.n_thinking_trials > 0


@dataclass
class LoggerConfig:
    backend: str = MISSING
    csv: bool = MISSING
    mode: str = "offline"  # wandb only
    project: str = "obelisk"  # wandb only


@dataclass
class TrainConfig:
    episodes: int = MISSING
    eval_every: int = MISSING
    eval_envs: int = MISSING
    checkpoint_every: int = MISSING
    log_every: int = MISSING
    init_agent: Optional[str] = None  # start from this agent's weights (agent.pt or agent_training.pt)
    # Play training and evaluation episodes on plain tensors (obelisk/fast_episode.py: TorchRL's
    # step loop's episodes, tests/test_fast_episode.py); false: TorchRL's loop.
    fast_rollout: bool = True
    snapshot_every: int = 0  # > 0: also write agent_<episode>.pt this often
    keep: str = "last"  # agent.pt's weights: last | best_validation (obelisk.choices.KEEP_RULES)


@dataclass
class EvalConfig:
    n_envs: int = MISSING
    modes: Optional[List[str]] = None  # imaginations to compare; None: [thinking.mode]
    task_file: Optional[str] = None
    pool_file: Optional[str] = None  # a training run's curriculum.json: evaluate on its tasks
    actions: str = "sample"  # sample | mode (the policy's most likely action; a diagnostic)
    agent_checkpoint: str = MISSING
    worldmodel_checkpoint: str = MISSING


@dataclass
class WorldModelSizes:
    hidden_autoencoder: int = MISSING
    hidden_predictor: int = MISSING
    latent_bits: int = MISSING
    decoder_kernel: int = 0  # D's local convolution over s_t's planes (0: none, the paper; nets.py)


@dataclass
class AutoencoderConfig:
    steps: int = MISSING
    lr: float = MISSING
    batch_size: int = MISSING
    reward_weight: float = MISSING
    obs_loss: str = "mse"  # the bits' loss: mse (the paper) or bce (obelisk.worldmodel.train)


@dataclass
class PredictorConfig:
    steps: int = MISSING
    lr: float = MISSING
    batch_size: int = MISSING
    grad_clip: float = MISSING


@dataclass
class WorldModelDataConfig:
    n_tasks: int = MISSING
    batch: int = MISSING
    autoencoder_episodes: int = MISSING
    predictor_episodes: int = MISSING
    eval_episodes: int = MISSING


@dataclass
class WorldModelConfig:
    sizes: WorldModelSizes = field(default_factory=WorldModelSizes)
    autoencoder: AutoencoderConfig = field(default_factory=AutoencoderConfig)
    predictor: PredictorConfig = field(default_factory=PredictorConfig)
    data: WorldModelDataConfig = field(default_factory=WorldModelDataConfig)
    checkpoint: str = MISSING


@dataclass
class BenchmarkConfig:
    families: List[str] = MISSING  # names in obelisk.tasks.families.suite.FAMILIES
    split: str = MISSING  # test | validation
    map_seed: int = 0  # draws the families' maps; the splits are fixed by it


@dataclass
class ObeliskConfig:
    env: EnvConfig = field(default_factory=EnvConfig)
    agent: AgentConfig = field(default_factory=AgentConfig)
    worldmodel: WorldModelConfig = field(default_factory=WorldModelConfig)
    curriculum: CurriculumConfig = field(default_factory=CurriculumConfig)
    thinking: ThinkingConfig = field(default_factory=ThinkingConfig)
    logger: LoggerConfig = field(default_factory=LoggerConfig)
    stage: str = MISSING
    seed: int = MISSING
    device: str = MISSING
    resume: bool = MISSING
    resume_accept_changes: bool = False  # resume=true with settings other than the checkpoint's (obelisk.train.resume)
    run_dir: str = MISSING
    train: TrainConfig = field(default_factory=TrainConfig)
    eval: EvalConfig = field(default_factory=EvalConfig)
    benchmark: BenchmarkConfig = field(default_factory=BenchmarkConfig)


ConfigStore.instance().store(name="obelisk_schema", node=ObeliskConfig)
