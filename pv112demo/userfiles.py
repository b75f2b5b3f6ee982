"""The user's files: read only regular files, never blocking; write atomically, losing nothing.

Every file a user names (a scene, a mesh and the files a mesh refers to, a lesson) is read with
:func:`read_user_file`, and every file the app writes for a user (a scene, a screenshot, a
lesson export) with :func:`write_user_file`. Both report any problem as one
:class:`UserFileError` line naming the file (shown with :func:`display_path`: control
characters and bytes that are not UTF-8 escaped, a very long name shortened).

Reading opens without blocking and without a controlling terminal, then checks with
``fstat`` that what it opened is a regular file no larger than the caller's limit, so a FIFO,
``/dev/zero``, a directory or a sparse 1 TB file is refused at once instead of hanging or
filling memory.

Writing goes to a unique temporary file in the target's folder (``mkstemp``), is flushed and
``fsync``-ed, and is moved into place by ``os.replace`` when overwriting is allowed, else by a
no-replace move (``os.link`` then unlinking the temporary, or ``renameat2(RENAME_NOREPLACE)``
where the file system has no hard links), so a file that appears meanwhile is kept. The
temporary is removed on every failure. A replaced file keeps its permissions; a new one gets
the umask's. A symbolic link at the target is followed: the file it points to is replaced and
the link stays.
"""

from __future__ import annotations

import contextlib
import ctypes
import errno
import os
import stat
import tempfile
from pathlib import Path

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
    flags = os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_NOCTTY", 0) | getattr(os, "O_CLOEXEC", 0)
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


def _umask() -> int:
    # /proc says it without changing it (os.umask can only set, and so briefly changes it).
    with contextlib.suppress(OSError, ValueError):
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("Umask:"):
                return int(line.split()[1], 8)
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


_RENAME_NOREPLACE = 1
_AT_FDCWD = -100


def _rename_noreplace(src: str, dst: str) -> None:
    """``renameat2(src, dst, RENAME_NOREPLACE)``: fails with FileExistsError if dst exists."""
    libc = ctypes.CDLL(None, use_errno=True)
    fn = getattr(libc, "renameat2", None)
    if fn is None:
        raise OSError(errno.ENOSYS, "renameat2 is not available")
    if fn(_AT_FDCWD, os.fsencode(src), _AT_FDCWD, os.fsencode(dst), _RENAME_NOREPLACE) != 0:
        code = ctypes.get_errno()
        raise OSError(code, os.strerror(code), dst)


def _move_noreplace(tmp: str, target: Path) -> None:
    """Move ``tmp`` to ``target`` unless ``target`` exists (then FileExistsError)."""
    try:
        os.link(tmp, target)
    except FileExistsError:
        raise
    except OSError as e:
        # No hard links here (FAT, some network file systems): a no-replace rename instead.
        if e.errno not in (errno.EPERM, errno.EOPNOTSUPP, errno.ENOSYS, errno.EMLINK,
                           errno.EXDEV):
            raise
        _rename_noreplace(tmp, str(target))
        return
    os.unlink(tmp)


def _fsync_folder(folder: Path) -> None:
    # Makes the new name itself durable; not every file system lets a folder be opened.
    with contextlib.suppress(OSError):
        fd = os.open(folder, os.O_RDONLY | getattr(os, "O_DIRECTORY", 0))
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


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
            permissions...); the temporary file is gone in every case.
    """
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
    folder = p.parent
    try:
        folder_ok = stat.S_ISDIR(os.stat(folder).st_mode)
    except OSError:
        folder_ok = False
    if not folder_ok:
        raise UserFileError(_("{name}: no such folder {folder}").format(
            name=name, folder=display_path(folder)))
    tmp = None
    try:
        fd, tmp = tempfile.mkstemp(dir=folder, prefix=f".{p.name[:64]}.", suffix=".tmp")
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            if st is not None:
                os.fchmod(fh.fileno(), stat.S_IMODE(st.st_mode))
                with contextlib.suppress(OSError):  # only root may give a file away
                    if (st.st_uid, st.st_gid) != (os.getuid(), os.getgid()):
                        os.fchown(fh.fileno(), st.st_uid, st.st_gid)
            else:
                os.fchmod(fh.fileno(), 0o666 & ~_umask())  # mkstemp's 0600 otherwise
            os.fsync(fh.fileno())
        if overwrite:
            os.replace(tmp, p)
        else:
            _move_noreplace(tmp, p)
        tmp = None
    except FileExistsError:
        raise UserFileError(_("{name}: appeared while saving; kept it, not overwritten "
                              "(choose another name or allow overwriting)").format(
            name=name)) from None
    except OSError as e:
        raise UserFileError(_cannot("{name}: cannot write: {why}", name, e)) from None
    finally:
        if tmp is not None:
            with contextlib.suppress(OSError):
                os.unlink(tmp)
    _fsync_folder(folder)
    return p
