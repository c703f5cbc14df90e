"""Realized values on disk, keyed by content hash, written atomically, verified on read.

A file `<hash>.val` holds a magic line with the SHA-256 of the payload, then
the payload (a pickle of the value as the runtime built it: an hj grid array
or tube, an hz set or tube). A file whose checksum does not match, or that
does not unpickle, is a corrupted entry: `get` deletes it and answers None, so
the value is recomputed, never trusted. Writes go to a temporary file in the
same folder and are renamed into place, so a reader never sees half a file.
The cache is the user's own folder: pickles are only read from it, never from
elsewhere.
"""

from __future__ import annotations

import hashlib
import os
import pickle
import tempfile
from pathlib import Path
from typing import Any

MAGIC = b"pyspect-value-1 "


class DiskCache:
    def __init__(self, folder: str | os.PathLike) -> None:
        self.folder = Path(folder)
        self.folder.mkdir(parents=True, exist_ok=True)
        self.rejected: list[str] = []  # hashes of corrupted entries found (and removed)

    def path(self, key: str) -> Path:
        return self.folder / f"{key}.val"

    def has(self, key: str) -> bool:
        return self.path(key).is_file()

    def get(self, key: str) -> Any | None:
        """The value stored under `key`, or None if absent or corrupted (then removed)."""
        try:
            data = self.path(key).read_bytes()
        except OSError:
            return None
        header, _, payload = data.partition(b"\n")
        expected = MAGIC + hashlib.sha256(payload).hexdigest().encode()
        if header == expected:
            try:
                return pickle.loads(payload)  # noqa: S301 - our own cache folder, checksummed
            except Exception:  # noqa: BLE001 - any failure to unpickle means corruption
                pass
        self.rejected.append(key)
        self.path(key).unlink(missing_ok=True)
        return None

    def put(self, key: str, value: Any) -> None:
        payload = pickle.dumps(value, protocol=pickle.HIGHEST_PROTOCOL)
        data = MAGIC + hashlib.sha256(payload).hexdigest().encode() + b"\n" + payload
        fd, tmp = tempfile.mkstemp(dir=self.folder, prefix=f".{key}.", suffix=".tmp")
        try:
            with os.fdopen(fd, "wb") as out:
                out.write(data)
                out.flush()
                os.fsync(out.fileno())
            os.replace(tmp, self.path(key))
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
