"""Atomic file output: write to a temporary name in the same folder, then rename."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from antibend.parameters import ParameterError, Vehicle
from antibend.parameters.config import dump_vehicle

__all__ = ["atomic_write", "ensure_writable_dir", "ensure_writable_file", "save_vehicle"]


def ensure_writable_file(path, key: str = "--out") -> Path:
    """Check that file ``path`` can be written: its folder exists and is writable."""
    path = Path(path)
    if path.is_dir():
        raise ParameterError(key, str(path), "must be a file name, not a folder")
    if not path.resolve().parent.is_dir():
        raise ParameterError(key, str(path), "must be in an existing folder")
    ensure_writable_dir(path.resolve().parent, key=key)
    return path


def ensure_writable_dir(path, key: str = "--out") -> Path:
    """Create folder ``path`` if needed; ParameterError if it cannot be written."""
    path = Path(path)
    try:
        path.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=path, prefix=".antibend-probe-"):
            pass
    except OSError as err:
        raise ParameterError(key, str(path), f"must be a folder that can be written ({err.strerror})") from None
    return path


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def atomic_write(path, data: str | bytes) -> Path:
    """Write ``data`` to ``path`` so that a failure leaves no half-written file."""
    path = Path(path)
    mode = "wb" if isinstance(data, bytes) else "w"
    try:
        fd, tmp = tempfile.mkstemp(dir=path.parent or ".", prefix=f".{path.name}.", suffix=".tmp")
    except OSError as err:
        raise ParameterError("output", str(path), f"must be a file that can be written ({err.strerror})") from None
    try:
        with os.fdopen(fd, mode, **({} if mode == "wb" else {"encoding": "utf-8", "newline": ""})) as fh:
            fh.write(data)
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600; give the file the usual mode
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def save_vehicle(vehicle: Vehicle, path) -> Path:
    """Write ``vehicle`` to a TOML file (atomically); loading it back gives an equal vehicle."""
    import tomli_w

    text = "# antibend parameter file: SI units (m, kg, s, N, Pa); inf allowed for K\n"
    text += tomli_w.dumps(dump_vehicle(vehicle))
    return atomic_write(path, text)
