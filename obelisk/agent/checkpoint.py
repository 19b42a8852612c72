"""Saving a trained agent on its own (the shipped ``checkpoints/<preset>/agent.pt``) and loading it back.

The file records the network's sizes, so the architecture comes from the file;
sizes that the env fixes (input, actions) must match the env's specs.
"""

from obelisk.agent.egocentric import EgocentricView
from obelisk.agent.lstm import LSTMActorCritic
from obelisk.checkpoint import CheckpointError, load_checkpoint, save_checkpoint


def agent_signature(agent: LSTMActorCritic) -> dict:
    return {
        "hidden_size": agent.hidden_size,
        "obs_size": agent.obs_size,
        "n_actions": agent.n_actions,
        "egocentric_radius": agent.egocentric_radius,
    }


def _egocentric_radius(path: str, lstm_inputs: int, obs_size: int) -> int:
    """The view radius a checkpoint's LSTM input width implies (0: the flat env input)."""
    if lstm_inputs == obs_size:
        return 0
    for radius in range(1, 9):
        if EgocentricView(radius).out_size == lstm_inputs:
            return radius
    raise CheckpointError(
        f"checkpoint {path} has an LSTM input of {lstm_inputs}, which neither the "
        f"env's input ({obs_size}) nor any egocentric view gives"
    )


def save_agent(path: str, agent: LSTMActorCritic, manifest: dict) -> None:
    save_checkpoint(
        path, {"agent": agent.state_dict(), "manifest": manifest}, kind="agent", signature=agent_signature(agent)
    )


def load_agent(path: str, observation_spec, action_spec) -> tuple[LSTMActorCritic, dict]:
    """The agent in ``path`` (an exported agent or a training checkpoint) and its manifest."""
    try:
        payload = load_checkpoint(path, "agent")
    except CheckpointError as err:
        if "holds a 'agent_training'" not in str(err):
            raise
        payload = load_checkpoint(path, "agent_training")
    state = payload["agent"]
    hidden = state["lstm.lstm.weight_hh_l0"].shape[1]
    lstm_inputs = state["lstm.lstm.weight_ih_l0"].shape[1]
    radius = _egocentric_radius(path, lstm_inputs, observation_spec["observation"].shape[-1])
    agent = LSTMActorCritic(observation_spec, action_spec, hidden_size=hidden, egocentric_radius=radius)
    want = {"lstm_inputs": agent.lstm_input_size, "n_actions": agent.n_actions}
    have = {"lstm_inputs": lstm_inputs, "n_actions": state["actor.module.0.module.weight"].shape[0]}
    for key, value in have.items():
        if value != want[key]:
            raise CheckpointError(f"checkpoint {path} has {key}={value}, the env needs {key}={want[key]}")
    agent.load_state_dict(state)
    return agent, payload.get("manifest", {"episode": payload.get("episode")})


def load_agent_weights(path: str, agent: LSTMActorCritic) -> None:
    """Load the exported agent ``path`` into ``agent``, which must have its sizes."""
    agent.load_state_dict(load_checkpoint(path, "agent", agent_signature(agent))["agent"])
