"""Reading a wandb offline run back: the records of its ``.wandb`` transaction logs.

wandb 0.31 ships no Python reader of these files (its ``datastore`` module is gone); the format
is LevelDB's log format behind a 7-byte header (``:W&B``, magic 0xBEE1, version): 32 KiB blocks
of chunks, each ``crc32 (4), length (2), type (1)`` then the bytes of one protobuf ``Record``,
whole (type 1) or split over first (2), middle (3) and last (4) chunks.
"""

import glob
import json
import os
import struct
import time

from wandb.proto import wandb_internal_pb2

BLOCK, HEADER = 32768, 7
FULL, FIRST, MIDDLE, LAST = 1, 2, 3, 4


def records(path: str):
    """Every protobuf Record of one ``.wandb`` file, in order (a torn last record is left out)."""
    with open(path, "rb") as f:
        data = f.read()
    ident, magic, _ = struct.unpack("<4sHB", data[:HEADER])
    assert ident == b":W&B" and magic == 0xBEE1, f"{path} is not a wandb transaction log"
    pos, parts = HEADER, []
    while pos + HEADER <= len(data):
        if BLOCK - pos % BLOCK < HEADER:  # the rest of a block too short for a chunk header is padding
            pos += BLOCK - pos % BLOCK
            continue
        _, length, kind = struct.unpack("<IHB", data[pos : pos + HEADER])
        if kind == 0:  # zero padding to the block's end
            pos += BLOCK - pos % BLOCK
            continue
        body = data[pos + HEADER : pos + HEADER + length]
        if len(body) < length:
            break
        pos += HEADER + length
        parts = [body] if kind in (FULL, FIRST) else parts + [body]
        if kind in (FULL, LAST):
            record = wandb_internal_pb2.Record()
            record.ParseFromString(b"".join(parts))
            yield record


def _row(items) -> dict:
    """A history row; media (a table, an image) come as nested keys, rebuilt here as dicts."""
    row = {}
    for item in items:
        *parents, last = [item.key] if item.key else list(item.nested_key)
        node = row
        for parent in parents:
            node = node.setdefault(parent, {})
        node[last] = json.loads(item.value_json)
    return row


def offline_runs(run_dir: str) -> list[dict]:
    """Each offline run file under ``<run_dir>/wandb``, oldest first: its run id, history rows and summary."""
    runs = []
    for path in sorted(glob.glob(os.path.join(run_dir, "wandb", "offline-run-*", "*.wandb"))):
        run_id, rows, summary = None, [], {}
        for record in records(path):
            kind = record.WhichOneof("record_type")
            if kind == "run":
                run_id = record.run.run_id
            elif kind == "history":
                rows.append(_row(record.history.item))
            elif kind == "summary":
                summary.update(_row(record.summary.update))
        runs.append({"path": path, "id": run_id, "rows": rows, "summary": summary})
    return runs


def finished_runs(run_dir: str, timeout: float = 30.0) -> list[dict]:
    """``offline_runs`` once the newest file has ended its run: ``finish()`` returns before wandb's
    service has written the last records of an offline run (a killed run's file never ends)."""
    deadline = time.monotonic() + timeout
    while True:
        paths = sorted(glob.glob(os.path.join(run_dir, "wandb", "offline-run-*", "*.wandb")))
        if paths and any(r.WhichOneof("record_type") == "exit" for r in records(paths[-1])):
            return offline_runs(run_dir)
        assert time.monotonic() < deadline, f"no finished wandb run under {run_dir}"
        time.sleep(0.1)
