"""Atomic output: files written under a temporary name and renamed, folders staged and swapped in.

* :func:`atomic_write` — one file: written to a temporary sibling, then renamed over the target;
* :func:`staged_folder` — a command that writes several files writes them into a temporary
  sibling folder, which replaces the target folder only once everything is written, so an
  interrupted run leaves the previous complete folder exactly as it was.

Temporary names start with ``.antibend-tmp-`` so that they are recognisable; those left by a
run that was killed (SIGKILL cannot be caught) are removed by the next run into the same folder.
A run writing a folder holds a lock file beside it (``.antibend-tmp-NAME.lock``, with its
process id): a second run into the same folder is refused, naming the folder, until the first
has finished (a lock whose process has died is taken over).

Creating a temporary and swapping a staged folder in are each one step that an interrupt
does not split: :func:`interrupt` (the command line's handler of Ctrl-C and SIGTERM) raises
:class:`KeyboardInterrupt` at once, except inside such a step, where it is deferred to the
step's end, so a temporary is always known to the code that removes it and a previous
folder is never left moved aside.
"""

from __future__ import annotations

import contextlib
import errno
import os
import shutil
import socket
import tempfile
import threading
import time
from pathlib import Path

from antibend.parameters import ParameterError, Vehicle
from antibend.parameters.config import dump_vehicle

__all__ = [
    "TMP_PREFIX",
    "OutputError",
    "atomic_write",
    "check_distinct_outputs",
    "check_output_file",
    "check_output_folder",
    "ensure_writable_dir",
    "ensure_writable_file",
    "interrupt",
    "save_vehicle",
    "staged_folder",
]

#: Prefix of every temporary file or folder this package creates beside an output.
TMP_PREFIX = ".antibend-tmp-"

#: The main thread's steps an interrupt must not split: their depth, and an interrupt deferred.
_STEPS = {"depth": 0, "pending": False}


def interrupt(signum=None, frame=None) -> None:
    """A signal handler: raise :class:`KeyboardInterrupt`, or defer it to the end of an unsplittable step.

    ``antibend.cli.main`` installs it for SIGINT and SIGTERM.  Signal handlers run on the main
    thread, where the steps of :func:`atomic_write` and :func:`staged_folder` that create a
    temporary or swap a folder in are marked (:func:`_unsplit`).

    Parameters
    ----------
    signum : int, optional
        The signal (unused).
    frame : frame, optional
        The interrupted frame (unused).

    Returns
    -------
    None
        It raises :class:`KeyboardInterrupt`, unless a step defers it.

    Raises
    ------
    KeyboardInterrupt
        Outside an unsplittable step.
    """
    if _STEPS["depth"] > 0:
        _STEPS["pending"] = True
        return
    raise KeyboardInterrupt


@contextlib.contextmanager
def _unsplit():
    """A step (on the main thread) that :func:`interrupt` does not split: an interrupt is raised after it."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    _STEPS["depth"] += 1
    try:
        yield
    finally:
        _STEPS["depth"] -= 1
        if _STEPS["depth"] == 0 and _STEPS["pending"]:
            _STEPS["pending"] = False
            raise KeyboardInterrupt


class OutputError(ParameterError):
    """An output could not be written (full disk, file-size limit, …); nothing was changed.

    Parameters
    ----------
    key : str
        The option or argument that names the output (e.g. ``"path"``; a command names its option).
    value : str
        The output path.
    allowed : str
        What went wrong, e.g. the operating system's reason.
    """


def _mode_read_only(path: Path) -> bool:
    """No write permission bit at all: read-only even for a user (root) whom the OS would let write."""
    return not (path.stat().st_mode & 0o222)


def check_output_file(path, key: str = "path", suffixes: tuple[str, ...] | None = None) -> Path:
    """Check, before any computation, that the file ``path`` may be written by :func:`atomic_write`.

    Allowed: a new name in an existing, writable folder, or an existing regular file
    that is not read-only.  A symbolic link is followed: the file it points to is
    replaced, the link is kept.

    Parameters
    ----------
    path : str or Path
        The output file.
    key : str
        The CLI option or library argument named in an error.
    suffixes : tuple of str, optional
        Allowed file-name endings (e.g. ``(".csv",)``).

    Returns
    -------
    Path
        The file that will be written (the link's target for a link).

    Raises
    ------
    ParameterError
        Empty name, a folder, a device or other non-regular file, a read-only file,
        a missing or read-only folder, or a wrong suffix.
    """
    if path is None or str(path).strip() == "":
        raise ParameterError(key, "" if path is None else str(path), "must name an output file")
    given = Path(path)
    target = Path(os.path.realpath(given))
    if suffixes is not None and target.suffix.lower() not in suffixes and given.suffix.lower() not in suffixes:
        raise ParameterError(key, str(given), f"must end in {' or '.join(suffixes)}")
    if target.exists():
        if target.is_dir():
            raise ParameterError(key, str(given), "must be a file name, not a folder")
        if not target.is_file():
            raise ParameterError(
                key, str(given), "must be a regular file or a new name (a device or pipe is not replaced)"
            )
        if _mode_read_only(target) or not os.access(target, os.W_OK):
            raise ParameterError(
                key, str(given), "is read-only: it is not replaced (make it writable or choose another name)"
            )
    elif given.is_symlink():
        raise ParameterError(key, str(given), f"is a link to {os.readlink(given)}, which does not exist")
    if not target.parent.is_dir():
        raise ParameterError(key, str(given), "must be in an existing folder")
    ensure_writable_dir(target.parent, key=key, create=False)
    return target


#: The older name of :func:`check_output_file`.
ensure_writable_file = check_output_file


def check_distinct_outputs(outputs: dict) -> None:
    """Refuse two outputs that are the same file or folder (e.g. ``--out x.csv --png x.csv``).

    Parameters
    ----------
    outputs : dict
        Option or argument name → path (None entries are skipped).
    """
    seen: dict[str, str] = {}
    for key, path in outputs.items():
        if path is None or str(path) == "":
            continue
        real = os.path.realpath(path)
        if real in seen:
            raise ParameterError(key, str(path), f"is the same file as {seen[real]}: each output needs its own name")
        seen[real] = key


def ensure_writable_dir(path, key: str = "path", create: bool = True) -> Path:
    """Create folder ``path`` if needed (``create``); ParameterError if it cannot be written.

    Parameters
    ----------
    path : str or path-like
        The folder.
    key : str
        Name of the argument or flag that gave ``path`` (for the error message).
    create : bool
        Create the folder (and its parents) if it does not exist.

    Returns
    -------
    Path
        ``path`` as a :class:`~pathlib.Path`.

    Raises
    ------
    ParameterError
        The folder cannot be created, is read-only or cannot be written to.
    """
    path = Path(path)
    try:
        if create:
            path.mkdir(parents=True, exist_ok=True)
        if _mode_read_only(path):
            raise PermissionError(13, "the folder is read-only")
        with tempfile.NamedTemporaryFile(dir=path, prefix=f"{TMP_PREFIX}probe."):
            pass
    except OSError as err:
        raise ParameterError(key, str(path), f"must be a folder that can be written ({err.strerror})") from None
    return path


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def atomic_write(path, data, key: str = "output") -> Path:
    """Write ``data`` to ``path`` so that a failure leaves no half-written file.

    The data go to a temporary sibling (``.antibend-tmp-NAME.*.tmp``), are flushed to
    disk, and the temporary is renamed over ``path``; a link is followed (its target
    is replaced).  A device, a folder or a read-only file is refused.

    Parameters
    ----------
    path : str or path-like
        File to write.
    data : str, bytes-like or callable
        Contents: text, bytes (``bytes``, ``bytearray`` or a ``memoryview``, written as it is),
        or ``write(fh)`` that writes them into the temporary's binary file object (a writer
        that streams a large file, e.g. ``lambda fh: ds.to_netcdf(fh)``, without a copy of
        it in memory).
    key : str
        Name of the argument or flag that gave ``path`` (for the error message).

    Returns
    -------
    Path
        The file written: the absolute, link-resolved path (:func:`check_output_file`).

    Raises
    ------
    ParameterError
        ``path`` is not a regular file or new name (see :func:`check_output_file`).
    OutputError
        The write failed (full disk ``ENOSPC``, file-size limit ``EFBIG``, …); the
        temporary is removed and an existing ``path`` is unchanged.
    """
    path = check_output_file(path, key)
    mode = "wb" if callable(data) or isinstance(data, (bytes, bytearray, memoryview)) else "w"
    _remove_stale(path.parent, path.name)
    fd = tmp = None
    try:
        with _unsplit():  # the temporary is named here before an interrupt can leave it behind
            try:
                fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f"{TMP_PREFIX}{path.name}.", suffix=".tmp")
            except OSError as err:
                raise OutputError(key, str(path), f"must be a file that can be written ({err.strerror})") from None
        fh = os.fdopen(fd, mode, **({} if mode == "wb" else {"encoding": "utf-8", "newline": ""}))
        fd = None  # the file object owns it now
        with fh:
            if callable(data):
                data(fh)
            else:
                fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600; give the file the usual mode
        os.replace(tmp, path)
    except OSError as err:
        _discard(fd, tmp)
        reason = err.strerror or type(err).__name__
        if err.errno == errno.EFBIG:
            reason += ": the file-size limit (ulimit -f) is lower than the output"
        raise OutputError(key, str(path), f"could not be written ({reason}); nothing was changed") from None
    except BaseException:
        _discard(fd, tmp)
        raise
    return path


def _discard(fd, tmp) -> None:
    """Close ``fd`` (if still open here) and remove the temporary ``tmp`` (if made)."""
    if fd is not None:
        with contextlib.suppress(OSError):
            os.close(fd)
    if tmp is not None:
        Path(tmp).unlink(missing_ok=True)


def save_vehicle(vehicle: Vehicle, path) -> Path:
    """Write ``vehicle`` to a TOML file (atomically); loading it back gives the same values.

    The file's comment header names the preset it was compared with and lists every value that
    differs from it (:func:`~antibend.parameters.vehicle_changes`), each with the preset's value;
    a preset with changes is saved as ``PRESET, modified``
    (:func:`~antibend.parameters.saved_name`), so that the file never reads as the preset.

    Parameters
    ----------
    vehicle : Vehicle
        Parameters to save.
    path : str or path-like
        TOML file to write.

    Returns
    -------
    Path
        The file written (as :func:`atomic_write` returns it).
    """
    from dataclasses import replace

    from antibend.parameters import check_path, check_type

    check_type("vehicle", vehicle, Vehicle, "a Vehicle (e.g. antibend.reference_vehicle())")
    check_path("path", path)
    import tomli_w

    from antibend.parameters import base_preset, saved_name, vehicle_changes

    text = "# antibend parameter file: SI units (m, kg, s, N, Pa); inf allowed for K\n"
    changes = vehicle_changes(vehicle)
    text += f"# preset: {base_preset(vehicle)}; " + (
        "modified, changed against it:\n"
        + "".join(f"#   {k} = {v!r} (preset {r!r})\n" for k, (v, r) in changes.items())
        if changes
        else "nothing changed against it\n"
    )
    text += tomli_w.dumps(dump_vehicle(replace(vehicle, name=saved_name(vehicle))))
    return atomic_write(path, text)


#: A write probe older than this was left by a killed run [s] (a live probe lasts microseconds).
_STALE_PROBE_S = 60.0


def _remove_stale(parent: Path, name: str) -> None:
    """Remove the temporary files and folders that an earlier, killed run left for ``name`` (and old probes)."""
    now = time.time()
    for probe in parent.glob(f"{TMP_PREFIX}probe.*"):
        with contextlib.suppress(OSError):
            if now - probe.lstat().st_mtime > _STALE_PROBE_S:
                probe.unlink()
    for stale in parent.glob(f"{TMP_PREFIX}{name}.*"):
        if stale.name == _lock_path(parent / name).name:
            continue  # the lock of the run that is writing (or of a dead one: taken over by _lock)
        if stale.is_dir() and not stale.is_symlink():
            shutil.rmtree(stale, ignore_errors=True)
        else:
            stale.unlink(missing_ok=True)


def _lock_path(path: Path) -> Path:
    return path.parent / f"{TMP_PREFIX}{path.name}.lock"


def _lock_owner(lock: Path) -> str | None:
    """Who holds ``lock``: ``"process N"`` (on this machine) if it is alive, None if nobody does."""
    try:
        text = lock.read_text(encoding="utf-8").split()
    except (OSError, UnicodeDecodeError):
        return None
    if len(text) < 2:
        return None
    host, pid = text[0], text[1]
    if host != socket.gethostname():
        return f"process {pid} on {host}"
    try:
        os.kill(int(pid), 0)
    except ProcessLookupError:
        return None  # died: its lock is stale
    except (PermissionError, ValueError, OverflowError):
        return f"process {pid}"
    return f"process {pid}" if int(pid) != os.getpid() else None


def _busy(path: Path, key: str) -> ParameterError:
    owner = _lock_owner(_lock_path(path))
    return ParameterError(
        key,
        str(path),
        f"is being written by another antibend run ({owner}); wait for it to finish or choose another folder",
    )


@contextlib.contextmanager
def _lock(path: Path, key: str):
    """Hold the lock of output folder ``path`` for the block (refused if a live run holds it)."""
    lock = _lock_path(path.resolve())
    made = False
    try:
        with _unsplit():  # made and known together: an interrupt cannot leave it behind
            for _ in range(2):
                try:
                    fd = os.open(lock, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o644)
                    made = True
                    break
                except FileExistsError:
                    if _lock_owner(lock) is not None:
                        raise _busy(path, key) from None
                    lock.unlink(missing_ok=True)  # a dead run's lock
                except OSError as err:
                    reason = f"must be in a folder that can be written ({err.strerror})"
                    raise ParameterError(key, str(path), reason) from None
            else:
                raise _busy(path, key)
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(f"{socket.gethostname()} {os.getpid()}\n")
        yield
    finally:
        if made:
            lock.unlink(missing_ok=True)


def check_output_folder(path, key: str = "path") -> Path:
    """Check, before any computation, that :func:`staged_folder` can write ``path``; create nothing.

    Parameters
    ----------
    path : str or path-like
        The path.
    key : str
        Name of the argument or flag that gave ``path`` (for the error message).

    Returns
    -------
    Path
        ``path`` as a :class:`~pathlib.Path` (not resolved).

    Raises
    ------
    ParameterError
        ``path`` is a file or a link, or its parent folder is missing or cannot be written.
    """
    if path is None or str(path).strip() in ("", "."):
        raise ParameterError(key, "" if path is None else str(path), "must name an output folder")
    path = Path(path)
    if path.exists() and (path.is_symlink() or not path.is_dir()):
        raise ParameterError(key, str(path), "must be a folder (or a new path), not a file or a link")
    parent = path.resolve().parent
    if not parent.is_dir():
        raise ParameterError(key, str(path), "must be in an existing folder")
    ensure_writable_dir(parent, key=key)
    if _lock_path(path.resolve()).exists() and _lock_owner(_lock_path(path.resolve())) is not None:
        raise _busy(path, key)
    return path


@contextlib.contextmanager
def staged_folder(path, key: str = "path"):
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
    with _lock(path, key):
        _remove_stale(parent, path.name)  # under the lock: no other live run's stage is there
        with _staged(path, parent, key) as folder:
            yield folder


@contextlib.contextmanager
def _staged(path: Path, parent: Path, key: str):
    """Yield a new stage; on success swap it in for ``path`` (the body of :func:`staged_folder`)."""
    stage = None
    try:
        with _unsplit():  # made and known together: an interrupt cannot leave it behind
            try:
                stage = Path(tempfile.mkdtemp(dir=parent, prefix=f"{TMP_PREFIX}{path.name}."))
            except OSError as err:
                reason = f"must be in a folder that can be written ({err.strerror})"
                raise ParameterError(key, str(path), reason) from None
        try:
            yield stage
        except OutputError as err:
            raise OutputError(key, str(path), f"{err.value}: {err.allowed}; the previous folder is unchanged") from None
        os.chmod(stage, 0o777 & ~_umask())
        old = None
        with _unsplit():  # the stage swapped in for the previous folder (then removed), or nothing changed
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
        if stage is not None and stage.exists():
            shutil.rmtree(stage, ignore_errors=True)
