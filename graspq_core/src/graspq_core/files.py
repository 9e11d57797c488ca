"""Writing output files: only regular files, whole or not at all, and errors that name the path.

A command's output path is the user's to choose, so it may name something that is not a file
(``/dev/sda``, a FIFO another program reads, a symbolic link into someone else's folder). Writing a
temporary file and renaming it onto such a path would silently replace the device node or the
link; writing through it would feed a device or block on a FIFO. :func:`atomic_write` refuses
every target that exists and is not a regular file, writes a temporary file next to it, and
renames it into place only when the content is complete, so an interrupted or failed write
leaves the earlier file (or nothing) and never a truncated one.
"""

import contextlib
import os
import stat
import uuid

from graspq_core.errors import InputError

_KINDS = ((stat.S_ISDIR, 'a folder'), (stat.S_ISCHR, 'a character device'),
          (stat.S_ISBLK, 'a block device'), (stat.S_ISFIFO, 'a FIFO'),
          (stat.S_ISSOCK, 'a socket'), (stat.S_ISLNK, 'a symbolic link'))


def kind_of(path):
    """What ``path`` is, without following a symbolic link.

    Returns
    -------
    kind : str or None
        ``None`` when nothing is there, ``'a regular file'``, or the kind (``'a FIFO'``, ...).
    """
    try:
        mode = os.lstat(path).st_mode
    except FileNotFoundError:
        return None
    return _kind(mode)


def _kind(mode):
    if stat.S_ISREG(mode):
        return 'a regular file'
    return next((name for test, name in _KINDS if test(mode)), 'not a regular file')


def check_output_path(path):
    """Raise :class:`InputError` unless ``path`` is absent or a regular file (replaceable).

    Parameters
    ----------
    path : str or os.PathLike
    """
    kind = kind_of(path)
    if kind not in (None, 'a regular file'):
        raise InputError(f'{os.fspath(path)} is {kind}, not a regular file: graspq writes '
                         f'only regular files (give another path)')


@contextlib.contextmanager
def atomic_write(path, mode='w', **open_kwargs):
    """Open a temporary file next to ``path`` for writing; on a clean exit rename it onto ``path``.

    The target must be absent or a regular file (:func:`check_output_path`). On an error the
    temporary file is removed and ``path`` is left as it was; an ``OSError`` without a file name
    (a full disk reports none) or naming the temporary file is raised again with ``path`` as its
    file name.

    Parameters
    ----------
    path : str or os.PathLike
    mode : str
        ``'w'`` (text) or ``'wb'``; ``open_kwargs`` go to :func:`open` (``encoding``, ``newline``).

    Yields
    ------
    file : the open temporary file
    """
    path = os.fspath(path)
    check_output_path(path)
    folder, name = os.path.split(path)
    # 'x' creates a new file with the usual umask permissions and never follows a planted link
    tmp = os.path.join(folder, f'.{name}.{uuid.uuid4().hex[:12]}.tmp')
    try:
        with open(tmp, mode.replace('w', 'x'), **open_kwargs) as handle:
            yield handle
        check_output_path(path)   # something else may have appeared there meanwhile
        os.replace(tmp, path)
    except OSError as exc:
        _remove(tmp)
        if exc.filename in (None, tmp):
            raise OSError(exc.errno, exc.strerror, path) from exc
        raise
    except BaseException:
        _remove(tmp)
        raise


def _remove(path):
    with contextlib.suppress(FileNotFoundError):
        os.remove(path)


def save_figure(figure, path, **savefig_kwargs):
    """``figure.savefig`` through :func:`atomic_write`; the format is the file name's extension
    (``.png`` when there is none).

    Parameters
    ----------
    figure : matplotlib.figure.Figure
    path : str or os.PathLike
    """
    extension = os.path.splitext(os.fspath(path))[1].lstrip('.').lower()
    with atomic_write(path, 'wb') as handle:
        figure.savefig(handle, format=extension or 'png', **savefig_kwargs)


def check_input_file(path, what='file'):
    """Raise :class:`InputError` unless ``path`` is a regular file (symbolic links followed).

    Reading a FIFO blocks until someone writes to it and a device may never end: an input that
    is not a regular file is refused before it is opened.

    Parameters
    ----------
    path : str or os.PathLike
    what : str
        what the file is, for the message (``'mesh'``, ``'bag file'``)
    """
    try:
        mode = os.stat(path).st_mode
    except FileNotFoundError:
        raise InputError(f'cannot read {os.fspath(path)}: no such {what}') from None
    except OSError as exc:
        raise InputError(f'{os.fspath(path)}: cannot read {what} ({exc.strerror})') from None
    if not stat.S_ISREG(mode):
        raise InputError(f'{os.fspath(path)} is {_kind(mode)}, not a regular {what}')
