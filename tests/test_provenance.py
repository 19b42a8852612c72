"""Provenance: the commit an artefact names (obelisk.provenance)."""


def test_the_manifest_names_the_commit_read_once_per_process(monkeypatch):
    """The commit is read at the first call and kept: an artefact written after a later checkout
    still names the code the process ran."""
    import re
    import subprocess

    from obelisk import provenance

    provenance.code_commit.cache_clear()
    first = provenance.code_commit()
    assert re.fullmatch(r"[0-9a-f]{40}(-dirty)?", first)
    monkeypatch.setattr(subprocess, "run", lambda *a, **k: (_ for _ in ()).throw(AssertionError("read again")))
    assert provenance.code_commit() == first


def test_the_manifest_names_the_numeric_platform_and_loads_safely(tmp_path):
    """Float kernels differ between torch versions and CPU instruction sets, so a manifest says which ran."""
    import torch
    from omegaconf import OmegaConf

    from obelisk.checkpoint import load_checkpoint, manifest, save_checkpoint

    saved = manifest(OmegaConf.create({"seed": 3}), episodes=2)
    assert saved["platform"] == {
        "torch": str(torch.__version__),
        "cpu_capability": torch.backends.cpu.get_cpu_capability(),
        "threads": torch.get_num_threads(),
    }
    assert saved["seed"] == 3 and saved["episodes"] == 2
    path = str(tmp_path / "agent.pt")
    save_checkpoint(path, {"manifest": saved}, kind="agent", signature={})
    assert load_checkpoint(path, kind="agent")["manifest"]["platform"] == saved["platform"]  # weights_only
