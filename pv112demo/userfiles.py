"""The user's files: read only regular files, never blocking; write atomically, losing nothing.

Every file a user names (a scene, a mesh and the files a mesh refers to, a lesson) is read with
:func:`read_user_file`, and every file the app writes for a user (a scene, a screenshot, a
lesson export) with :func:`write_user_file` (a set of files all or none:
:func:`write_user_files`). Both report any problem as one :class:`UserFileError` line naming
the file (shown with :func:`display_path`: control characters and bytes that are not UTF-8
escaped, a very long name shortened).

Reading opens in binary mode (``O_BINARY``: Windows would otherwise turn CRLF into LF and stop
at a Ctrl Z in a binary mesh), without blocking and without a controlling terminal where the
system has those flags, then checks with ``fstat`` that what it opened is a regular file no
larger than the caller's limit, so a FIFO, ``/dev/zero``, a directory or a sparse 1 TB file
is refused at once instead of hanging or filling memory.

Writing goes to a unique temporary file in the target's folder (``mkstemp``), is flushed and
``fsync``-ed, and is moved into place by ``os.replace`` when overwriting is allowed (on
Windows retried for a second while another program holds the target), else by a no-replace
move, so a file that appears meanwhile is kept: Windows' own ``os.rename`` (it never
replaces); elsewhere ``os.link`` then unlinking the temporary, or where the file system has
no hard links (FAT) ``renameat2(RENAME_NOREPLACE)`` (Linux) / ``renamex_np(RENAME_EXCL)``
(macOS), or where that is refused too, claiming the name with an exclusive create and
replacing that empty file. The temporary is removed on every failure, SIGINT and SIGTERM are
held until the write is done or undone, and the app's own temporaries of the same file that a
killed save left (older than :data:`STALE_AFTER`) are removed by the next save. A replaced
file keeps its permissions; a new one gets the umask's. A symbolic link at the target is
followed: the file it points to is replaced and the link stays. Only capabilities are probed
(``hasattr(os, "fchmod")``), never platform names, except where Windows' semantics differ
(``os.name == "nt"``: rename, a held file).
"""

from __future__ import annotations

import contextlib
import ctypes
import errno
import os
import signal
import stat
import threading
import time
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pv112demo.i18n import N_, _
from pv112demo.kinds import printable

#: How long a file name may be shown in a message (the middle of a longer one is elided).
NAME_LIMIT = 120
_CHUNK = 1 << 20


class UserFileError(ValueError):
    """A user's file that cannot be read or written; the message is one line naming it."""


def display_path(path: str | os.PathLike[str] | bytes) -> str:
    """A path as messages show it: one line, escaped, at most :data:`NAME_LIMIT` long."""
    text = os.fsdecode(path) if isinstance(path, bytes) else str(path)
    return printable(text, NAME_LIMIT)


def size_text(n: int) -> str:
    """A byte count for messages ("1.5 MiB")."""
    for unit, scale in (("GiB", 1 << 30), ("MiB", 1 << 20), ("KiB", 1 << 10)):
        if n >= scale:
            return f"{n / scale:.3g} {unit}"
    return _("{n} bytes").format(n=n)


def user_path(path: str | os.PathLike[str]) -> Path:
    """The path with ``~`` / ``~user`` expanded; a NUL byte or an unknown user refused.

    Raises:
        UserFileError: the name holds a NUL byte, or names a user this machine does not have.
    """
    text = os.fspath(path)
    if isinstance(text, bytes):
        text = os.fsdecode(text)
    if "\0" in text:
        raise UserFileError(_("{name}: the file name holds a NUL byte").format(
            name=display_path(text)))
    expanded = os.path.expanduser(text)
    if expanded.startswith("~"):
        user = expanded[1:].split(os.sep, 1)[0]
        what = _("no user '{user}'").format(user=printable(user, 40)) if user else \
            _("no home folder ($HOME unset)")
        raise UserFileError(_("{name}: {what} on this machine for '~'").format(
            name=display_path(text), what=what))
    return Path(expanded)


_NOT_REGULAR = (
    (stat.S_ISDIR, N_("a directory")),
    (stat.S_ISFIFO, N_("a FIFO (named pipe)")),
    (stat.S_ISCHR, N_("a character device")),
    (stat.S_ISBLK, N_("a block device")),
    (stat.S_ISSOCK, N_("a socket")),
)


def _file_type(mode: int) -> str:
    for test, name in _NOT_REGULAR:
        if test(mode):
            return _(name)
    return _("not a regular file")


def os_problem(e: OSError) -> str:
    """What an OSError means for a user's file, in words (no errno numbers, one line)."""
    known = {
        errno.ENOENT: N_("no such file"),
        errno.ELOOP: N_("a loop of symbolic links"),
        errno.ENAMETOOLONG: N_("the name is too long for the file system"),
        errno.ENOTDIR: N_("a part of the path is not a folder"),
        errno.EACCES: N_("permission denied"),
        errno.EPERM: N_("operation not permitted"),
        errno.ENOSPC: N_("no space left on the device"),
        errno.EDQUOT: N_("disk quota exceeded"),
        errno.EROFS: N_("read-only file system"),
        errno.EISDIR: N_("is a directory"),
    }
    if e.errno in known:
        return _(known[e.errno])
    return printable(e.strerror or type(e).__name__, NAME_LIMIT)


def _no_such(name: str, what: str) -> str:
    return _("{name}: no such {what}").format(name=name, what=_(what))


def _cannot(template: str, name: str, e: OSError) -> str:
    return _(template).format(name=name, why=os_problem(e))


def _unusable(name: str, e: Exception) -> str:
    return _("{name}: not a usable file name ({reason})").format(name=name, reason=e)


def _not_a(name: str, mode: int, what: str) -> str:
    return _("{name}: is {type}, not a {what}").format(name=name, type=_file_type(mode),
                                                        what=_(what))


#: The templates _cannot fills (listed here for the catalogue).
_CANNOT = (N_("{name}: cannot open: {why}"), N_("{name}: cannot read: {why}"),
           N_("{name}: cannot write: {why}"))


#: Binary (Windows), never blocking on a FIFO, no controlling terminal, not inherited: each
#: where the system has it (Windows lacks O_NONBLOCK, O_NOCTTY and O_CLOEXEC).
_READ_FLAG_NAMES = ("O_BINARY", "O_NONBLOCK", "O_NOCTTY", "O_CLOEXEC", "O_NOINHERIT")


def read_flags() -> int:
    """The flags :func:`read_user_file` opens with besides O_RDONLY: those this system has."""
    flags = 0
    for flag in _READ_FLAG_NAMES:
        flags |= getattr(os, flag, 0)
    return flags


def read_user_file(path: str | os.PathLike[str], what: str, limit: int) -> bytes:
    """The bytes of a user's regular file of at most ``limit`` bytes.

    Args:
        path: The file (``~`` expanded).
        what: What the file should be, for messages ("scene file", "mesh file").
        limit: The largest size accepted, in bytes.

    Raises:
        UserFileError: one line naming the file: missing, not a regular file (directory,
            FIFO, device, socket), a symbolic-link loop, a bad name, unreadable, too large.
    """
    p = user_path(path)
    name = display_path(p)
    flags = os.O_RDONLY | read_flags()
    try:
        fd = os.open(p, flags)
    except FileNotFoundError:
        raise UserFileError(_no_such(name, what)) from None
    except OSError as e:
        raise UserFileError(_cannot("{name}: cannot open: {why}", name, e)) from None
    except ValueError as e:  # what the OS cannot take as a name at all
        raise UserFileError(_unusable(name, e)) from None
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            raise UserFileError(_not_a(name, st.st_mode, what))
        too_big = _("{name}: is {size}; a {what} may be at most {limit}").format(
            name=name, size=size_text(st.st_size), what=_(what), limit=size_text(limit))
        if st.st_size > limit:
            raise UserFileError(too_big)
        chunks, total = [], 0
        while total <= limit:  # the file may grow while it is read: never past limit + 1
            chunk = os.read(fd, min(_CHUNK, limit + 1 - total))
            if not chunk:
                break
            chunks.append(chunk)
            total += len(chunk)
        if total > limit:
            raise UserFileError(too_big)
        return b"".join(chunks)
    except OSError as e:
        raise UserFileError(_cannot("{name}: cannot read: {why}", name, e)) from None
    finally:
        os.close(fd)


def stat_user_file(path: str | os.PathLike[str], what: str) -> tuple[Path, os.stat_result]:
    """(the resolved path, its stat) of a user's regular file, for cache keys.

    Raises:
        UserFileError: as :func:`read_user_file` (except the size, which reading checks).
    """
    p = user_path(path)
    name = display_path(p)
    try:
        st = os.stat(p)
        resolved = p.resolve()
    except FileNotFoundError:
        raise UserFileError(_no_such(name, what)) from None
    except OSError as e:
        raise UserFileError(_cannot("{name}: cannot open: {why}", name, e)) from None
    except (ValueError, RuntimeError) as e:  # RuntimeError: resolve() of a link loop
        raise UserFileError(_unusable(name, e)) from None
    if not stat.S_ISREG(st.st_mode):
        raise UserFileError(_not_a(name, st.st_mode, what))
    return resolved, st


# --------------------------------------------------------------------------------------------
# Writing
# --------------------------------------------------------------------------------------------

#: A temporary of ours this old (seconds) is left over from a save that was killed: the next
#: save of the same file removes it. Younger ones may belong to a save in progress.
STALE_AFTER = 60.0
#: How long a replace waits for another program to let go of the target (Windows: a viewer,
#: an antivirus scanner or OneDrive holding it open), as pip does.
REPLACE_PATIENCE = 1.0
#: mkstemp's random part: 8 characters of this alphabet (tempfile's own).
_RANDOM = frozenset("abcdefghijklmnopqrstuvwxyz0123456789_")
_TMP_SUFFIX = ".tmp"


def _tmp_prefix(name: str) -> str:
    return f".{name[:64]}."


def _is_our_temporary(entry: str, name: str) -> bool:
    """Whether ``entry`` is a temporary that a save of ``name`` makes (``.NAME.xxxxxxxx.tmp``)."""
    prefix = _tmp_prefix(name)
    if not (entry.startswith(prefix) and entry.endswith(_TMP_SUFFIX)):
        return False
    middle = entry[len(prefix):-len(_TMP_SUFFIX)]
    return len(middle) == 8 and set(middle) <= _RANDOM


def _umask() -> int:
    # /proc says it without changing it (os.umask can only set, and so briefly changes it).
    with contextlib.suppress(OSError, ValueError):
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("Umask:"):
                return int(line.split()[1], 8)
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


_RENAME_NOREPLACE = 1  # Linux renameat2
_RENAME_EXCL = 4  # macOS renamex_np
_AT_FDCWD = -100
#: What a file system without hard links answers os.link (FAT, exFAT, some network shares).
_NO_LINKS = frozenset({errno.EPERM, errno.EOPNOTSUPP, errno.ENOTSUP, errno.ENOSYS,
                       errno.EMLINK, errno.EXDEV})
#: What a no-replace rename answers where the system or the file system lacks it.
_NO_NOREPLACE = frozenset({errno.ENOSYS, errno.EINVAL, errno.EOPNOTSUPP, errno.ENOTSUP})


def _libc() -> ctypes.CDLL | None:
    if os.name == "nt":  # no C library to dlopen by None; Windows' rename never replaces
        return None
    try:
        return ctypes.CDLL(None, use_errno=True)
    except (OSError, TypeError):
        return None


def _rename_noreplace(src: str, dst: str) -> None:
    """Rename unless ``dst`` exists (then FileExistsError), by the system's own call.

    Linux: ``renameat2(RENAME_NOREPLACE)``; macOS: ``renamex_np(RENAME_EXCL)``. Where neither
    exists, or the file system refuses it, OSError(ENOSYS / ENOTSUP / EINVAL).
    """
    libc = _libc()
    linux = getattr(libc, "renameat2", None) if libc is not None else None
    mac = getattr(libc, "renamex_np", None) if libc is not None else None
    if linux is not None:
        done = linux(_AT_FDCWD, os.fsencode(src), _AT_FDCWD, os.fsencode(dst),
                     _RENAME_NOREPLACE)
    elif mac is not None:
        done = mac(os.fsencode(src), os.fsencode(dst), _RENAME_EXCL)
    else:
        raise OSError(errno.ENOSYS, "no rename without replace on this system")
    if done != 0:
        code = ctypes.get_errno()
        if code == errno.EEXIST:
            raise FileExistsError(code, os.strerror(code), dst)
        raise OSError(code, os.strerror(code), dst)


def _claim_and_replace(tmp: str, target: Path) -> None:
    """The last resort: claim ``target`` by an exclusive create, then replace that.

    The empty file made first means the name is ours: nobody else's file is ever replaced;
    between the two steps a reader would see an empty file.
    """
    flags = (os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_BINARY", 0)
             | getattr(os, "O_CLOEXEC", 0) | getattr(os, "O_NOINHERIT", 0))
    os.close(os.open(target, flags, 0o600))  # FileExistsError: theirs, kept
    claimed = os.stat(target)
    try:
        _replace(tmp, target)
    except BaseException:
        with contextlib.suppress(OSError):  # only the empty file we made
            now = os.stat(target)
            if (now.st_ino, now.st_dev, now.st_size) == (claimed.st_ino, claimed.st_dev, 0):
                os.unlink(target)
        raise


def _move_noreplace(tmp: str, target: Path) -> None:
    """Move ``tmp`` to ``target`` unless ``target`` exists (then FileExistsError)."""
    if os.name == "nt":
        os.rename(tmp, target)  # Windows' rename refuses an existing target
        return
    try:
        os.link(tmp, target)
    except FileExistsError:
        raise
    except OSError as e:
        if e.errno not in _NO_LINKS:
            raise
        # No hard links here (FAT on a USB stick, some network shares).
        try:
            _rename_noreplace(tmp, str(target))
        except FileExistsError:
            raise
        except OSError as e2:  # macOS on FAT: ENOTSUP; an old kernel: ENOSYS / EINVAL
            if e2.errno not in _NO_NOREPLACE:
                raise
            _claim_and_replace(tmp, target)
        return
    os.unlink(tmp)


def _replace(tmp: str, target: Path) -> None:
    """``os.replace``; on Windows retried for a second while another program holds the target.

    pip does the same: antivirus scanners, indexers, OneDrive and viewers let go soon.
    """
    waited, pause = 0.0, 0.05
    while True:
        try:
            os.replace(tmp, target)
            return
        except PermissionError:
            if os.name != "nt" or waited >= REPLACE_PATIENCE:
                raise
        time.sleep(pause)
        waited += pause
        pause = min(pause * 2, 0.25)


def _fsync_folder(folder: Path) -> None:
    # Makes the new name itself durable; not every system lets a folder be opened (Windows).
    with contextlib.suppress(OSError):
        fd = os.open(folder, os.O_RDONLY | getattr(os, "O_DIRECTORY", 0))
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


def remove_stale_temporaries(folder: Path, name: str, now: float | None = None) -> int:
    """Remove what killed saves of ``name`` left in ``folder`` (older than STALE_AFTER).

    Only the app's own temporaries of that one file, only regular files, only the user's own
    where the system has users; a younger one may be a save in progress and stays.

    Returns:
        How many were removed.
    """
    now = time.time() if now is None else now
    uid = os.getuid() if hasattr(os, "getuid") else None
    removed = 0
    with contextlib.suppress(OSError), os.scandir(folder) as entries:
        for entry in entries:
            if not _is_our_temporary(entry.name, name):
                continue
            with contextlib.suppress(OSError):
                st = entry.stat(follow_symlinks=False)
                if not stat.S_ISREG(st.st_mode) or now - st.st_mtime < STALE_AFTER:
                    continue
                if uid is not None and st.st_uid != uid:
                    continue
                os.unlink(os.path.join(folder, entry.name))
                removed += 1
    return removed


@contextlib.contextmanager
def signals_deferred() -> Iterator[None]:
    """Hold SIGINT, SIGTERM (and SIGHUP) until the block ends, then deliver them.

    A save interrupted by Ctrl C or a ``kill`` then either finishes or cleans up before the
    process stops as it was asked to: no temporary stays. Only the main thread can hold
    signals; elsewhere the block runs as is.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    caught: list[int] = []
    previous: dict[int, Any] = {}
    for name in ("SIGINT", "SIGTERM", "SIGHUP"):
        sig = getattr(signal, name, None)
        if sig is None:
            continue
        with contextlib.suppress(ValueError, OSError):
            previous[sig] = signal.signal(sig, lambda signum, _frame: caught.append(signum))
    try:
        yield
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, signal.SIG_DFL if handler is None else handler)
        for sig in dict.fromkeys(caught):
            signal.raise_signal(sig)


@dataclass
class _Target:
    """Where one file will be written: the path (a link's target), its stat if it exists."""

    path: Path
    name: str
    existing: os.stat_result | None


def _target(path: str | os.PathLike[str], what: str, overwrite: bool) -> _Target:
    """The checked target of a write (see :func:`write_user_file`)."""
    p = user_path(path)
    name = display_path(p)
    try:
        if p.is_symlink():
            p = Path(os.path.realpath(p, strict=True))
        st = os.stat(p)
    except FileNotFoundError:
        if p.is_symlink():
            raise UserFileError(_("{name}: a symbolic link to a missing file; not followed, "
                                  "not replaced").format(name=name)) from None
        st = None
    except OSError as e:
        raise UserFileError(_cannot("{name}: cannot write: {why}", name, e)) from None
    except ValueError as e:
        raise UserFileError(_unusable(name, e)) from None
    if st is not None:
        if not stat.S_ISREG(st.st_mode):
            raise UserFileError(_("{name}: is {type}; not replaced by a {what}").format(
                name=name, type=_file_type(st.st_mode), what=_(what)))
        if not overwrite:
            raise UserFileError(_("{name}: exists; not overwritten (choose another name or "
                                  "allow overwriting)").format(name=name))
    try:
        folder_ok = stat.S_ISDIR(os.stat(p.parent).st_mode)
    except OSError:
        folder_ok = False
    if not folder_ok:
        raise UserFileError(_("{name}: no such folder {folder}").format(
            name=name, folder=display_path(p.parent)))
    return _Target(p, name, st)


def _set_mode(fd: int, tmp: str, mode: int) -> None:
    # os.fchmod is missing on Windows before Python 3.13: the name does it there.
    if hasattr(os, "fchmod"):
        os.fchmod(fd, mode)
    else:
        os.chmod(tmp, mode)


def _temporary(t: _Target, data: bytes) -> str:
    """``data`` in a new temporary beside the target, with the target's mode, fsynced."""
    import tempfile  # a save's, not the start's (tempfile imports random, shutil)

    fd, tmp = tempfile.mkstemp(dir=t.path.parent, prefix=_tmp_prefix(t.path.name),
                               suffix=_TMP_SUFFIX)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            st = t.existing
            if st is not None:
                _set_mode(fh.fileno(), tmp, stat.S_IMODE(st.st_mode))
                if hasattr(os, "fchown") and hasattr(os, "getuid"):
                    with contextlib.suppress(OSError):  # only root may give a file away
                        if (st.st_uid, st.st_gid) != (os.getuid(), os.getgid()):
                            os.fchown(fh.fileno(), st.st_uid, st.st_gid)
            else:
                _set_mode(fh.fileno(), tmp, 0o666 & ~_umask())  # mkstemp's 0600 otherwise
            os.fsync(fh.fileno())
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
    return tmp


def _publish(t: _Target, tmp: str, overwrite: bool) -> None:
    if overwrite:
        _replace(tmp, t.path)
    else:
        _move_noreplace(tmp, t.path)


def _write_error(t: _Target, e: OSError) -> UserFileError:
    if isinstance(e, FileExistsError):
        return UserFileError(_("{name}: appeared while saving; kept it, not overwritten "
                               "(choose another name or allow overwriting)").format(
            name=t.name))
    if os.name == "nt" and isinstance(e, PermissionError) and t.existing is not None:
        return UserFileError(_("{name}: cannot write: another program holds it open (a "
                               "viewer, an antivirus scanner, OneDrive?); close it and save "
                               "again").format(name=t.name))
    return UserFileError(_cannot("{name}: cannot write: {why}", t.name, e))


def write_user_file(path: str | os.PathLike[str], data: bytes, what: str,
                    overwrite: bool = False) -> Path:
    """Write ``data`` to a user's file atomically; nothing existing is lost or half-written.

    Args:
        path: The target (``~`` expanded). A symbolic link is followed: the file it points
            to is written, the link stays.
        data: The whole content.
        what: What the file is, for messages ("scene file", "screenshot").
        overwrite: Whether an existing file may be replaced. Without it, an existing file is
            an error, and so is one that appears while writing (it is kept).

    Returns:
        The path of the file written (the link's target for a link).

    Raises:
        UserFileError: one line naming the file: it exists (and may not be replaced), it is
            not a regular file, its folder is missing, or the write failed (disk full,
            permissions, held open by another program...); the temporary file is gone in
            every case, and so are the app's own stale ones of that file.
    """
    t = _target(path, what, overwrite)
    with signals_deferred():
        remove_stale_temporaries(t.path.parent, t.path.name)
        tmp = None
        try:
            tmp = _temporary(t, data)
            _publish(t, tmp, overwrite)
            tmp = None
        except OSError as e:
            raise _write_error(t, e) from None
        finally:
            if tmp is not None:
                with contextlib.suppress(OSError):
                    os.unlink(tmp)
    _fsync_folder(t.path.parent)
    return t.path


def write_user_files(items: Sequence[tuple[str | os.PathLike[str], bytes]],
                     what: str) -> list[Path]:
    """Write several new files all or none: a set (a lesson's images) is never left partial.

    Every file goes to a temporary first (a full disk fails here, before any is published);
    then each is moved into place without replacing anything; if one cannot be (a file that
    appeared meanwhile), those already published are removed again and every temporary is
    deleted.

    Args:
        items: (path, content) of each file; none may exist.
        what: What the files are, for messages ("screenshot").

    Returns:
        The paths written, in order.

    Raises:
        UserFileError: as :func:`write_user_file` without ``overwrite``, for the first file
            that failed; nothing of the set is left behind.
    """
    targets = [_target(path, what, False) for path, _data in items]
    published: list[tuple[_Target, os.stat_result]] = []
    temporaries: list[str] = []
    with signals_deferred():
        current = targets[0] if targets else None
        try:
            for t in targets:
                remove_stale_temporaries(t.path.parent, t.path.name)
            for t, (_path, data) in zip(targets, items):
                current = t
                temporaries.append(_temporary(t, data))
            for t, tmp in zip(targets, list(temporaries)):
                current = t
                _move_noreplace(tmp, t.path)
                temporaries.remove(tmp)
                published.append((t, os.stat(t.path)))
        except OSError as e:
            for t, st in published:  # only the files this call made
                with contextlib.suppress(OSError):
                    now = os.stat(t.path)
                    if (now.st_ino, now.st_dev) == (st.st_ino, st.st_dev):
                        os.unlink(t.path)
            assert current is not None
            raise _write_error(current, e) from None
        finally:
            for tmp in temporaries:
                with contextlib.suppress(OSError):
                    os.unlink(tmp)
    for folder in dict.fromkeys(t.path.parent for t in targets):
        _fsync_folder(folder)
    return [t.path for t in targets]
