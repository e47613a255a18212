"""The command line's file discipline: bounded reads, safe writes, output paths checked before any work.

Reading: every text file is decoded as UTF-8 (a bad byte is named with its offset), JSON is
parsed with a nesting limit and with integers capped in length, and a file larger than a cap is
refused before it is read (``/dev/zero`` is not a plan). Every failure is an `InputError` whose
message names the file and, where it can, the line and field; the CLI prints it as one line.

Writing: a file is written to a temporary file in the same folder and renamed into place
(`os.replace`), so a reader sees the old bytes or the new ones, never half a file; a folder is
built beside its destination and moved in at the end. What the output path names is respected:
a symbolic link is followed and its target replaced (the link stays a link); a device, FIFO or
socket (``/dev/null``, ``/dev/stdout``, a pipe) is written through, never replaced; a regular file
keeps its permission bits, and a new one gets the umask's (0666 less the umask). Nothing is ever
read from an output path, except the earlier lines of a recording that is appended to. `check_output_path` runs before the
work starts, so a run is never thrown away for a typo in an output path. Writes that must wait
for the end of a command (a recording appended call by call) are staged with `staged_append`
and land only when `commit_staged` runs; an interrupted or failed command calls
`discard_staged` and every pre-existing file keeps its bytes.
"""

from __future__ import annotations

import json
import os
import shutil
import stat
import tempfile
from pathlib import Path

MAX_JSON_DEPTH = 200  # deeper than any scene graph, case file or recording line we write
MAX_INT_DIGITS = 30  # node ids, seeds and counts fit in 20 digits; 30 leaves room and stays cheap
MAX_FILE_BYTES = 256 * 1024 * 1024  # larger inputs are refused rather than read into memory


class InputError(ValueError):
    """An input file (or stdin line) that cannot be used: one line naming where and why."""


# --------------------------------------------------------------------------- reading

def read_bytes(path, what: str = "file", limit: int = MAX_FILE_BYTES) -> bytes:
    """At most ``limit`` bytes of ``path``; more (a device, a runaway file) is an InputError, not a MemoryError."""
    try:
        with open(path, "rb") as handle:
            data = handle.read(limit + 1)
    except IsADirectoryError:
        raise InputError(f"{path}: {what} is a directory") from None
    except OSError as exc:
        raise InputError(f"{path}: cannot read the {what}: {exc.strerror or exc}") from None
    if len(data) > limit:
        raise InputError(f"{path}: the {what} is larger than {limit} bytes")
    return data


def decode_utf8(data: bytes, where: str) -> str:
    """``data`` as UTF-8 text; a bad byte is named by line and byte offset."""
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        raise InputError(f"{where}: line {line}: not UTF-8 text (byte 0x{data[exc.start]:02x} at offset "
                         f"{exc.start})") from None


def read_text(path, what: str = "file", limit: int = MAX_FILE_BYTES) -> str:
    """The UTF-8 text of ``path`` (see `read_bytes` and `decode_utf8`)."""
    return decode_utf8(read_bytes(path, what, limit), str(path))


def _bounded_int(text: str) -> int:
    digits = text.lstrip("-")
    if len(digits) > MAX_INT_DIGITS:
        raise InputError(f"an integer of {len(digits)} digits (at most {MAX_INT_DIGITS} are accepted)")
    return int(text)


def _refuse_constant(name: str):
    raise InputError(f"{name} is not JSON")


def json_depth(value) -> int:
    """Nesting depth of a parsed JSON value (iterative: a deep value cannot overflow the stack here)."""
    deepest, stack = 0, [(value, 1)]
    while stack:
        item, depth = stack.pop()
        if isinstance(item, (dict, list)):
            deepest = max(deepest, depth)
            if depth > MAX_JSON_DEPTH:
                return depth
            stack.extend((child, depth + 1) for child in (item.values() if isinstance(item, dict) else item))
    return deepest


def loads_json(text: str, where: str, max_depth: int = MAX_JSON_DEPTH):
    """Parse JSON text; bad syntax, nesting deeper than ``max_depth``, huge integers, NaN are InputErrors."""
    try:
        value = json.loads(text, parse_int=_bounded_int, parse_constant=_refuse_constant)
    except RecursionError:
        raise InputError(f"{where}: JSON nested deeper than {max_depth} levels") from None
    except json.JSONDecodeError as exc:
        raise InputError(f"{where}: not valid JSON: {exc.msg} at line {exc.lineno}, column {exc.colno}") from None
    except InputError as exc:
        raise InputError(f"{where}: {exc}") from None
    except ValueError as exc:  # the interpreter's own integer limit, should a value slip past parse_int
        raise InputError(f"{where}: {exc}") from None
    if json_depth(value) > max_depth:
        raise InputError(f"{where}: JSON nested deeper than {max_depth} levels")
    return value


def load_json(path, what: str = "file"):
    """A JSON file, read as UTF-8 and parsed with `loads_json`."""
    return loads_json(read_text(path, what), str(path))


def json_lines(path, what: str = "file"):
    """(line number, value) for every non-blank line of a JSON Lines file; errors name the line."""
    for number, line in enumerate(read_text(path, what).splitlines(), start=1):
        if line.strip():
            yield number, loads_json(line, f"{path}: line {number}")


def parse_int(text: str, where: str, low: int | None = None, high: int | None = None) -> int:
    """A decimal integer of bounded size (and range), or an InputError naming ``where``."""
    stripped = text.strip()
    if len(stripped.lstrip("+-")) > MAX_INT_DIGITS or not stripped.lstrip("+-").isdigit():
        raise InputError(f"{where}: expected an integer of at most {MAX_INT_DIGITS} digits, got {text[:40]!r}")
    value = int(stripped)
    if (low is not None and value < low) or (high is not None and value > high):
        raise InputError(f"{where}: {value} is outside {low}..{high}")
    return value


MAX_SEED = 2 ** 63 - 1  # a seed travels to LLM servers as a signed 64-bit integer


def int_arg(text: str) -> int:
    """argparse type: a decimal integer of at most 19 digits (a 64-bit value)."""
    import argparse
    try:
        return parse_int(text, "value", -MAX_SEED - 1, MAX_SEED)
    except InputError as exc:
        raise argparse.ArgumentTypeError(str(exc).removeprefix("value: ")) from None


def seed_arg(text: str) -> int:
    """argparse type: a seed in 0 .. 2**63 - 1."""
    import argparse
    value = int_arg(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"--seed must be non-negative, got {value}")
    return value


MAX_SECONDS = 7 * 24 * 3600.0  # a week: longer than any wait a command should make, short enough for a timer


def seconds_arg(text: str) -> float:
    """argparse type: a finite number of seconds above 0, at most a week (``inf``, ``nan``, ``-1`` refused)."""
    import argparse
    import math
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number of seconds, got {text[:40]!r}") from None
    if not math.isfinite(value) or not 0 < value <= MAX_SECONDS:
        raise argparse.ArgumentTypeError(f"expected seconds above 0 and at most {MAX_SECONDS:g} (a week), "
                                         f"got {text[:40]!r}")
    return value


def number_list(text: str, where: str, low: float | None = 0.0) -> list[float]:
    """A comma-separated list of finite numbers (each at least ``low``); an empty item or a word is an InputError."""
    import math
    values = []
    for i, item in enumerate(text.split(","), start=1):
        try:
            value = float(item)
        except ValueError:
            raise InputError(f"{where}: item {i} is {item.strip()[:40]!r}, not a number (give e.g. 0,0.2,0.4)") \
                from None
        if not math.isfinite(value) or (low is not None and value < low):
            raise InputError(f"{where}: item {i} is {item.strip()}; expected a finite number"
                             + (f" of at least {low:g}" if low is not None else ""))
        values.append(value)
    return values


# --------------------------------------------------------------------------- writing

def check_output_path(path, what: str = "output file") -> Path:
    """Fail now, before any work, when ``path`` cannot be written later: its folder missing, it a folder."""
    raw = os.fspath(path)
    if raw == "" or raw.endswith(os.sep):  # Path() would quietly turn "x.svg/" into "x.svg"
        raise InputError(f"{raw or repr(raw)}: the {what} must name a file, not a folder")
    path = Path(path)
    folder = path.parent if str(path.parent) else Path(".")
    if path.is_dir():
        raise InputError(f"{path}: the {what} is a directory")
    if _written_through(path):  # a device or a pipe is written in place: it, not its folder, must be writable
        if not os.access(path, os.W_OK):
            raise InputError(f"{path}: the {what} is not writable")
        return path
    if not folder.is_dir():
        raise InputError(f"{path}: no such directory for the {what}: {folder}")
    if not os.access(folder, os.W_OK):
        raise InputError(f"{path}: the directory of the {what} is not writable")
    return path


def check_paths(outputs: dict, inputs: dict | None = None, folders: frozenset = frozenset()) -> None:
    """Before any work: every output path can be written (`check_output_path`, or `check_output_dir` for the
    flags in ``folders``), and no two of the command's paths, inputs and outputs alike, name one file.

    ``outputs`` map a flag (``"--svg"``) to its path or None (not given); ``inputs`` map what an input is
    (``"the recording --llm replays"``) to its path or None. Two paths are the same file when they resolve
    alike (links followed) or, both existing, `os.path.samefile` says so.
    """
    given = [(flag, path, True) for flag, path in outputs.items() if path is not None]
    given += [(flag, path, False) for flag, path in (inputs or {}).items() if path is not None]
    for flag, path, is_output in given:
        if is_output:
            if flag in folders:
                check_output_dir(path, f"{flag} folder")
            else:
                check_output_path(path, f"{flag} file")
    for i, (flag, path, is_output) in enumerate(given):
        for other, other_path, other_is_output in given[:i]:
            if not (is_output or other_is_output) or not _same_file(path, other_path):
                continue
            if is_output and other_is_output:
                raise InputError(f"{other} and {flag} name the same file {path}; give them different files")
            (output, written), read = ((other, other_path), flag) if other_is_output else ((flag, path), other)
            raise InputError(f"{output} {written} is {read} (both name the same file); write it to another file")


def _same_file(a, b) -> bool:
    if os.path.realpath(a) == os.path.realpath(b):
        return True
    try:
        return os.path.samefile(a, b)
    except OSError:  # one of them does not exist yet
        return False


def check_output_dir(path, what: str = "output folder") -> Path:
    """Like `check_output_path` for a folder that will be built aside and moved in."""
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise InputError(f"{path}: the {what} exists and is not a directory")
    if path.is_dir():  # its files are replaced one by one: it must be writable itself
        if not os.access(path, os.W_OK):
            raise InputError(f"{path}: the {what} is not writable")
    else:  # it is built beside itself: its parent must exist and be writable
        check_output_path(path, what)
    return path


def _written_through(path) -> bool:
    """True when ``path`` (after links) exists and is not a regular file: a device, FIFO or socket."""
    try:
        return not stat.S_ISREG(os.stat(path).st_mode)
    except OSError:
        return False


def _replaced_path(path: Path) -> Path:
    """The file an atomic write replaces: a symbolic link's final target, so that the link stays a link."""
    return Path(os.path.realpath(path)) if path.is_symlink() else path


def _new_file_mode() -> int:
    mask = os.umask(0o022)  # reading the umask means setting it; it is put back at once
    os.umask(mask)
    return 0o666 & ~mask


def write_through(path, data: bytes) -> None:
    """Write ``data`` into a device or pipe as it is (no temporary file, no rename)."""
    try:
        with open(path, "wb") as out:
            out.write(data)
    except OSError as exc:
        raise InputError(f"{path}: cannot write the output: {exc.strerror or exc}") from None


def atomic_write_bytes(path, data: bytes) -> None:
    """Write ``data`` to a temporary file beside ``path`` and rename it into place (see the module's rules)."""
    path = Path(path)
    if _written_through(path):
        write_through(path, data)
        return
    target = _replaced_path(path)
    folder = target.parent if str(target.parent) else Path(".")
    handle, temp = tempfile.mkstemp(dir=folder, prefix=f".{target.name}.", suffix=".tmp")
    try:
        with os.fdopen(handle, "wb") as out:
            out.write(data)
            out.flush()
            _copy_mode(out.fileno(), target)
            os.fsync(out.fileno())
        os.replace(temp, target)
    except BaseException:
        Path(temp).unlink(missing_ok=True)
        raise


def _copy_mode(fd: int, target: Path) -> None:
    """Give the temporary file the permissions (and, where allowed, the owner) the result should have."""
    try:
        old = os.stat(target)
    except FileNotFoundError:
        os.fchmod(fd, _new_file_mode())
        return
    os.fchmod(fd, stat.S_IMODE(old.st_mode))
    if (old.st_uid, old.st_gid) != (os.getuid(), os.getgid()):
        try:
            os.fchown(fd, old.st_uid, old.st_gid)
        except PermissionError:  # only root may give a file away; the bytes still land, owned by us
            pass


def atomic_write_text(path, text: str) -> None:
    atomic_write_bytes(path, text.encode("utf-8"))


class StagedDir:
    """A folder built beside ``final`` (``with StagedDir(final) as work: ...``) and moved in on success.

    On success each file of the staging folder replaces its namesake in ``final`` (created if need
    be) by `os.replace`, so files of ``final`` that the run did not write are kept; on any exception,
    Ctrl-C included, the staging folder is removed and ``final`` is untouched.
    """

    def __init__(self, final) -> None:
        self.final = Path(final)
        self.path: Path | None = None

    def __enter__(self) -> Path:
        parent = self.final.parent if str(self.final.parent) else Path(".")
        self.path = Path(tempfile.mkdtemp(dir=parent, prefix=f".{self.final.name}.", suffix=".tmp"))
        return self.path

    def __exit__(self, kind, value, traceback) -> None:
        try:
            if kind is None:
                self._move_in()
        finally:
            if self.path.exists():
                shutil.rmtree(self.path, ignore_errors=True)

    def _move_in(self) -> None:
        if not self.final.exists():
            os.replace(self.path, self.final)
            return
        for source in sorted(self.path.rglob("*")):
            target = self.final / source.relative_to(self.path)
            if source.is_dir():
                target.mkdir(exist_ok=True)
            else:
                os.replace(source, target)


class SwappedDir(StagedDir):
    """A folder rebuilt aside (``with SwappedDir(final) as work: ...``) and swapped in whole on success.

    ``work`` starts as a copy of ``final`` (empty if it does not exist), so a partial rebuild keeps
    the rest; on success ``final`` is renamed away, ``work`` renamed in and the old copy removed, so
    files the rebuild deleted are gone; on any exception, Ctrl-C included, ``final`` is untouched.
    """

    def __enter__(self) -> Path:
        super().__enter__()
        if self.final.is_dir():
            shutil.copytree(self.final, self.path, dirs_exist_ok=True)
        return self.path

    def _move_in(self) -> None:
        old = None
        if self.final.exists():
            old = Path(tempfile.mkdtemp(dir=self.path.parent, prefix=f".{self.final.name}.", suffix=".old"))
            os.replace(self.final, old / "previous")
        os.replace(self.path, self.final)
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)


# --------------------------------------------------------------------------- staged appends

_STAGED: dict[Path, Path] = {}  # final path -> temporary copy being appended to


def staged_append(path, keep: bool = True) -> Path:
    """The temporary file to append to in place of ``path`` (a copy of its current bytes, made once).

    A regular file's bytes are copied first (unless ``keep`` is false: the file is then replaced
    whole), so that the new lines follow the old ones; a device or pipe is never read: the staged
    lines are written through to it when the command succeeds.
    """
    path = Path(path)
    final = path if _written_through(path) else Path(os.path.realpath(path))
    if final not in _STAGED:
        check_output_path(final)
        handle, temp = tempfile.mkstemp(prefix=f".{final.name}.", suffix=".tmp",
                                        dir=None if _written_through(final) else final.parent)
        os.close(handle)
        if keep and final.exists() and not _written_through(final):
            shutil.copyfile(final, temp)
        _STAGED[final] = Path(temp)
    return _STAGED[final]


def commit_staged() -> None:
    """Move every staged file into place (the command succeeded)."""
    while _STAGED:
        final, temp = _STAGED.popitem()
        if _written_through(final):
            write_through(final, temp.read_bytes())
            temp.unlink(missing_ok=True)
            continue
        with open(temp, "rb+") as out:
            _copy_mode(out.fileno(), final)
        os.replace(temp, final)


def discard_staged() -> None:
    """Drop every staged file (the command failed or was interrupted): the originals keep their bytes."""
    while _STAGED:
        _, temp = _STAGED.popitem()
        temp.unlink(missing_ok=True)
