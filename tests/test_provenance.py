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
