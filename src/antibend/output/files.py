"""Atomic output: files written under a temporary name and renamed, folders staged and swapped in.

* :func:`atomic_write` — one file: written to a temporary sibling, then renamed over the target;
* :func:`staged_folder` — a command that writes several files writes them into a temporary
  sibling folder, which replaces the target folder only once everything is written, so an
  interrupted run leaves the previous complete folder exactly as it was.

Temporary names start with ``.antibend-tmp-`` so that they are recognisable; those left by a
run that was killed (SIGKILL cannot be caught) are removed by the next run into the same folder.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from pathlib import Path

from antibend.parameters import ParameterError, Vehicle
from antibend.parameters.config import dump_vehicle

__all__ = [
    "TMP_PREFIX",
    "atomic_write",
    "check_output_folder",
    "ensure_writable_dir",
    "ensure_writable_file",
    "save_vehicle",
    "staged_folder",
]

#: Prefix of every temporary file or folder this package creates beside an output.
TMP_PREFIX = ".antibend-tmp-"


def ensure_writable_file(path, key: str = "--out") -> Path:
    """Check that file ``path`` can be written: its folder exists and is writable.

    Parameters
    ----------
    path : str or path-like
        The path.
    key : str
        Name of the argument or flag that gave ``path`` (for the error message).
    """
    path = Path(path)
    if path.is_dir():
        raise ParameterError(key, str(path), "must be a file name, not a folder")
    if not path.resolve().parent.is_dir():
        raise ParameterError(key, str(path), "must be in an existing folder")
    ensure_writable_dir(path.resolve().parent, key=key)
    return path


def ensure_writable_dir(path, key: str = "--out") -> Path:
    """Create folder ``path`` if needed; ParameterError if it cannot be written.

    Parameters
    ----------
    path : str or path-like
        The path.
    key : str
        Name of the argument or flag that gave ``path`` (for the error message).
    """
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
    """Write ``data`` to ``path`` so that a failure leaves no half-written file.

    Parameters
    ----------
    path : str or path-like
        File to write.
    data : str or bytes
        Contents (text or binary).
    """
    path = Path(path)
    mode = "wb" if isinstance(data, bytes) else "w"
    try:
        fd, tmp = tempfile.mkstemp(dir=path.parent or ".", prefix=f"{TMP_PREFIX}{path.name}.", suffix=".tmp")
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
    """Write ``vehicle`` to a TOML file (atomically); loading it back gives an equal vehicle.

    Parameters
    ----------
    vehicle : Vehicle
        Parameters to save.
    path : str or path-like
        TOML file to write.
    """
    import tomli_w

    text = "# antibend parameter file: SI units (m, kg, s, N, Pa); inf allowed for K\n"
    text += tomli_w.dumps(dump_vehicle(vehicle))
    return atomic_write(path, text)


def _remove_stale(parent: Path, name: str) -> None:
    """Remove the temporary files and folders that an earlier, killed run left for ``name``."""
    for stale in parent.glob(f"{TMP_PREFIX}{name}.*"):
        if stale.is_dir() and not stale.is_symlink():
            shutil.rmtree(stale, ignore_errors=True)
        else:
            stale.unlink(missing_ok=True)


def check_output_folder(path, key: str = "--out") -> Path:
    """Check, before any computation, that :func:`staged_folder` can write ``path``; create nothing.

    Parameters
    ----------
    path : str or path-like
        The path.
    key : str
        Name of the argument or flag that gave ``path`` (for the error message).

    Raises
    ------
    ParameterError
        ``path`` is a file or a link, or its parent folder is missing or cannot be written.
    """
    path = Path(path)
    if str(path) in ("", "."):
        raise ParameterError(key, str(path), "must name an output folder")
    if path.exists() and (path.is_symlink() or not path.is_dir()):
        raise ParameterError(key, str(path), "must be a folder (or a new path), not a file or a link")
    parent = path.resolve().parent
    if not parent.is_dir():
        raise ParameterError(key, str(path), "must be in an existing folder")
    ensure_writable_dir(parent, key=key)
    return path


@contextlib.contextmanager
def staged_folder(path, key: str = "--out"):
    """Stage a folder of outputs: yield a temporary sibling, swap it in for ``path`` on success.

    Parameters
    ----------
    path : str or Path
        The output folder.  If it exists, it is replaced as a whole once the block
        succeeds; if the block fails or is interrupted, it is left exactly as it was
        and the staged files are removed.
    key : str
        The argument named in an error (a CLI flag or a library argument).

    Yields
    ------
    Path
        The folder to write into.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> out = pathlib.Path(tempfile.mkdtemp()) / "run"
    >>> with staged_folder(out) as folder:
    ...     _ = (folder / "a.txt").write_text("done")
    >>> sorted(p.name for p in out.iterdir())
    ['a.txt']
    """
    path = check_output_folder(path, key)
    parent = path.resolve().parent
    _remove_stale(parent, path.name)
    try:
        stage = Path(tempfile.mkdtemp(dir=parent, prefix=f"{TMP_PREFIX}{path.name}."))
    except OSError as err:
        raise ParameterError(key, str(path), f"must be in a folder that can be written ({err.strerror})") from None
    try:
        yield stage
        os.chmod(stage, 0o777 & ~_umask())
        old = None
        if path.exists():
            old = Path(tempfile.mkdtemp(dir=parent, prefix=f"{TMP_PREFIX}{path.name}.old."))
            os.rmdir(old)
            os.replace(path, old)
        try:
            os.replace(stage, path)
        except BaseException:
            if old is not None:
                os.replace(old, path)
            raise
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
    finally:
        if stage.exists():
            shutil.rmtree(stage, ignore_errors=True)
