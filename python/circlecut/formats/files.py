"""Reading and writing files: text in (from a path or standard input), text out through a
temporary file and a rename, so that a reader never sees a partial file and a failure leaves any
existing file untouched."""

from __future__ import annotations

import contextlib
import itertools
import json
import os
import shutil
import signal
import stat
import sys
import tempfile
from collections.abc import Callable, Iterable
from typing import Any

import numpy as np

from ..errors import FormatError, InputError

#: circlecut's temporary files and staging folders are ``.circlecut-<pid>-<random>.tmp`` beside the
#: output: a later write into the same folder removes those whose process no longer runs (killed by
#: SIGKILL, say). The name is short whatever the output's, so a name of 255 bytes is written too.
TEMP_PREFIX = ".circlecut-"
TEMP_SUFFIX = ".tmp"


def fast_json() -> Any:
    """orjson when it is installed (the ``json`` extra), else None: GeoJSON and TopoJSON are read and
    written with it several times faster than with the standard library (docs/datasets.md), and
    coordinates go out of their arrays without a list of Python floats."""
    try:
        import orjson
    except ImportError:
        return None
    return orjson


def dump_json(value: Any, default: Callable[[Any], Any] | None = None, fast: bool = True) -> str:
    """``value`` as compact JSON text, float64 arrays included; ``default`` makes what JSON lacks. With
    orjson (``fast_json``, unless ``fast`` is False) the arrays are written as they are; else by the
    standard library, as lists, refusing NaN and infinities (a ``ValueError``). orjson writes those
    as ``null``: it is given only documents read from JSON text, and arrays checked finite."""
    orjson = fast_json() if fast else None
    if orjson is not None:
        try:
            return str(orjson.dumps(value, default=default, option=orjson.OPT_SERIALIZE_NUMPY), "utf-8")
        except orjson.JSONEncodeError:
            pass  # what orjson cannot write (a whole number of more than 64 bits): the standard library

    def plain(item: Any) -> Any:
        if isinstance(item, np.ndarray):
            return item.tolist()
        if default is None:
            raise TypeError(f"{type(item).__name__} is not JSON")
        made = default(item)
        return made.tolist() if isinstance(made, np.ndarray) else made

    return json.dumps(value, default=plain, separators=(",", ":"), allow_nan=False)


def _has_long_whole_number(text: str | bytes) -> bool:
    """Whether the text has a whole number of 19 digits or more (digits not after a decimal point
    and not before one or an exponent: 0.00012345678901234567 is a float; a string of such digits
    counts too, and is only read slower). Found with numpy over the bytes: a regular expression took
    longer than orjson's whole parse."""
    data = np.frombuffer(
        text.encode("utf-8", "surrogatepass") if isinstance(text, str) else bytes(text), dtype=np.uint8
    )
    digit = (data >= ord("0")) & (data <= ord("9"))
    edges = np.diff(digit.view(np.int8), prepend=np.int8(0), append=np.int8(0))
    starts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)
    long = (ends - starts) >= 19
    if not long.any():
        return False
    starts, ends = starts[long], ends[long]
    before = np.where(starts > 0, data[np.maximum(starts - 1, 0)], ord(" "))
    after = np.where(ends < len(data), data[np.minimum(ends, len(data) - 1)], ord(" "))
    fraction = before == ord(".")
    float_ahead = (after == ord(".")) | (after == ord("e")) | (after == ord("E"))
    return bool((~fraction & ~float_ahead).any())


def parse_json(text: str | bytes, what: str) -> Any:
    """JSON text as Python objects; malformed, too deeply nested or oversized numbers are a
    ``FormatError`` naming ``what`` and the place. orjson (``fast_json``) reads it when installed;
    what it refuses (NaN, a whole number of more than 64 bits, a lone surrogate, a fault) is read
    again by the standard library, which answers as it would alone."""
    orjson = fast_json()
    # orjson reads a whole number beyond 64 bits as a float: text with a whole number of 19 digits
    # or more is left to the standard library (one linear scan).
    if orjson is not None and not _has_long_whole_number(text):
        try:
            return orjson.loads(text)
        except orjson.JSONDecodeError:
            pass

    def constant(name: str) -> Any:
        raise FormatError(f"{what}: {name} is not a number circlecut accepts")

    try:
        return json.loads(text, parse_constant=constant)
    except json.JSONDecodeError as exc:
        raise FormatError(f"{what}: {exc.msg} at line {exc.lineno} column {exc.colno}") from None
    except RecursionError:
        raise FormatError(f"{what}: nested too deeply to read") from None
    except FormatError:
        raise  # from ``constant``: it names ``what`` already
    except ValueError as exc:
        if "integer string conversion" in str(exc):
            limit = sys.get_int_max_str_digits()
            raise FormatError(f"{what}: a whole number has more than {limit} digits") from None
        raise FormatError(f"{what}: {exc}"[:200]) from None


#: What JSON text makes of a number.
_NUMBER_TYPES = {int, float}


def plain_positions(positions: list[Any]) -> bool:
    """Whether every position (GeoJSON's, TopoJSON's) is a list of two plain numbers, told by passes
    at C speed: a test of each coordinate in Python took half of reading a large map, and is left
    to name the fault where this says no."""
    return (
        set(map(type, positions)) <= {list}
        and set(map(len, positions)) <= {2}
        and set(map(type, itertools.chain.from_iterable(positions))) <= _NUMBER_TYPES
    )


#: Bytes read per piece: the progress line moves, and Ctrl-C is answered, between pieces.
READ_CHUNK = 16 * 1024 * 1024


def read_text(path: str, progress: Callable[[int, int | None], None] | None = None) -> str:
    """The text of ``path`` (``-``: standard input), as UTF-8, read in pieces; ``progress(done,
    total)`` is told the bytes read after each (``total`` None when the size is not known)."""
    if path == "-":
        if sys.stdin is None:  # started with stdin closed (<&-)
            raise FormatError("cannot read standard input: it is closed")
        data = _read_all(sys.stdin.buffer, None, progress)
    else:
        try:
            with open(path, "rb") as handle:
                info = os.fstat(handle.fileno())
                data = _read_all(handle, info.st_size if stat.S_ISREG(info.st_mode) else None, progress)
        except OSError as exc:
            raise OSError(exc.errno, f"cannot read {path}: {exc.strerror}") from None
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise FormatError(f"cannot read {path}: not UTF-8 text (byte {exc.start})") from None


def _read_all(handle: Any, size: int | None, progress: Callable[[int, int | None], None] | None) -> bytes | bytearray:
    """Every byte of ``handle``: into one buffer of the file's size when it is known (no second
    copy), else piece by piece."""
    if size is not None:
        buffer = bytearray(size)
        view, done = memoryview(buffer), 0
        while done < size:
            got = handle.readinto(view[done : done + READ_CHUNK])
            if not got:
                break
            done += got
            if progress is not None:
                progress(done, size)
        view.release()
        rest = handle.read()  # a file that grew while it was read
        return buffer[:done] + rest if done < size or rest else buffer
    pieces = []
    done = 0
    while True:
        piece = handle.read(READ_CHUNK)
        if not piece:
            break
        pieces.append(piece)
        done += len(piece)
        if progress is not None:
            progress(done, None)
    return b"".join(pieces)


def write_atomic(path: str, text: str | Iterable[str], progress: Callable[[int], None] | None = None) -> None:
    """Writes ``text`` (a string, or pieces of one made as they are written) to ``path`` (``-``:
    standard output) through a temporary file in the same folder and a rename. A symbolic link is
    written through to its target; a path that is neither absent nor a regular file (a folder, a
    device, a FIFO) is refused. The temporary file is removed when the write fails (a piece that
    cannot be made, too) or the process is stopped by SIGINT or SIGTERM. ``progress`` is told the
    characters written after each piece."""
    pieces = [text] if isinstance(text, str) else text
    if path == "-":
        if sys.stdout is None:  # started with stdout closed (>&-)
            raise FormatError("cannot write to standard output: it is closed (give -o FILE)")
        # Made whole first: a piece that fails must not leave half a document on the stream.
        sys.stdout.write("".join(pieces))
        sys.stdout.flush()
        return
    target, mode = replaceable(path)
    folder = os.path.dirname(target)
    remove_stale_temporaries(folder)
    with _removed_when_stopped(folder=folder) as guard:  # before the file exists: none slips between
        try:
            fd, tmp = tempfile.mkstemp(prefix=f"{TEMP_PREFIX}{os.getpid()}-", suffix=TEMP_SUFFIX, dir=folder)
        except OSError as exc:
            raise OSError(exc.errno, f"cannot write {path}: {exc.strerror}") from None
        guard.path = tmp
        try:
            with os.fdopen(fd, "w", encoding="utf-8", newline="") as handle:
                written = 0
                for piece in pieces:
                    handle.write(piece)
                    written += len(piece)
                    if progress is not None:
                        progress(written)
                handle.flush()
                os.fsync(handle.fileno())
            os.chmod(tmp, mode & 0o777 if mode is not None else _default_mode())
            os.replace(tmp, target)
        except BaseException as exc:
            _remove(tmp)
            if isinstance(exc, OSError):
                raise OSError(exc.errno, f"cannot write {path}: {exc.strerror}") from None
            raise


def replaceable(path: str, folders: bool = False) -> tuple[str, int | None]:
    """Where writing ``path`` writes (through a symbolic link, its target) and that file's mode (None
    if there is none yet); refuses a device, a FIFO or a socket, and a folder unless ``folders`` (a
    dataset written as a folder of parts)."""
    target = os.path.realpath(path)
    try:
        mode = os.stat(target).st_mode
    except FileNotFoundError:
        mode = None
    except OSError as exc:
        raise OSError(exc.errno, f"cannot write {path}: {exc.strerror}") from None
    if mode is not None and not (stat.S_ISREG(mode) or (folders and stat.S_ISDIR(mode))):
        kind = "a folder" if stat.S_ISDIR(mode) else "not a regular file"
        raise InputError(f"cannot write {path}: it is {kind}, and circlecut only replaces regular files")
    return target, mode


@contextlib.contextmanager
def staging_folder(folder: str) -> Any:
    """A new folder inside ``folder`` for the files of an output being written, named as circlecut's
    temporary files are: removed when the block ends, however it ends, and on SIGINT, SIGTERM or
    SIGHUP; a later run removes it if the process was killed."""
    remove_stale_temporaries(folder)
    # The handlers first: a signal between making the folder and catching it would leave the folder.
    with _removed_when_stopped(folder=folder) as guard:
        try:
            work = tempfile.mkdtemp(prefix=f"{TEMP_PREFIX}{os.getpid()}-", suffix=TEMP_SUFFIX, dir=folder)
        except OSError as exc:
            raise OSError(exc.errno, f"cannot write into {folder or '.'}: {exc.strerror}") from None
        guard.path = work
        try:
            yield work
        finally:
            _remove(work)


class _removed_when_stopped:
    """Removes ``path`` (a file or a folder) if SIGINT, SIGTERM or SIGHUP arrives while the block runs
    (then stops as the signal would have); the handlers before it are put back after."""

    SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)

    def __init__(self, path: str | None = None, folder: str | None = None):
        self.path, self.folder = path, folder
        self.before: dict[int, Any] = {}

    def _stop(self, signum: int, frame: Any) -> None:
        if self.path is not None:
            _remove(self.path)
        if self.folder is not None:  # one made but not yet known by its name: all of this process's
            for name in _listed(self.folder):
                if name.startswith(f"{TEMP_PREFIX}{os.getpid()}-") and name.endswith(TEMP_SUFFIX):
                    _remove(os.path.join(self.folder, name))
        previous = self.before.get(signum)
        if callable(previous):
            previous(signum, frame)
        elif signum == signal.SIGINT:
            raise KeyboardInterrupt
        else:
            raise SystemExit(128 + signum)

    def __enter__(self) -> _removed_when_stopped:
        try:
            for sig in self.SIGNALS:
                self.before[sig] = signal.signal(sig, self._stop)
        except ValueError:  # not the main thread: signals cannot be caught here
            self.before = {}
        return self

    def __exit__(self, *exc: object) -> None:
        for sig, handler in self.before.items():
            signal.signal(sig, handler)


def remove_stale_temporaries(folder: str) -> list[str]:
    """Removes the temporary files of circlecut processes that no longer run; returns their names."""
    removed: list[str] = []
    for name in _listed(folder):
        if not (name.startswith(TEMP_PREFIX) and name.endswith(TEMP_SUFFIX)):
            continue
        pid_text = name[len(TEMP_PREFIX) :].split("-", 1)[0]
        if not pid_text.isdigit() or _running(int(pid_text)):
            continue
        _remove(os.path.join(folder, name))
        removed.append(name)
    return removed


def _listed(folder: str) -> list[str]:
    try:
        return os.listdir(folder or ".")
    except OSError:
        return []


def _running(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OverflowError):
        return True
    return True


def _remove(path: str) -> None:
    if os.path.isdir(path) and not os.path.islink(path):
        shutil.rmtree(path, ignore_errors=True)
        return
    with contextlib.suppress(FileNotFoundError):
        os.unlink(path)


def _default_mode() -> int:
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask
