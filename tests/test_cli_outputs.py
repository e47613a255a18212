"""Outputs respect what their path names (docs/index.md, "The error path, writes and interrupts"): a device, FIFO
or socket is written through and never replaced, a symbolic link stays a link, a regular file keeps its mode and a
new one gets the umask's, nothing is read from an output path, and a path that cannot name a file is refused
before any work. Each case runs `lhref` in a subprocess, as root where the machine allows it and as an ordinary
user (nobody) where the behaviour differs."""

import os
import pwd
import stat
import subprocess
import sys
import threading
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
EXPORT = ("household", "export", "--split", "base", "--difficulty", "simple", "--task", "0", "--out")
TTA = ("tta", "--split", "base", "--difficulty", "simple", "--task", "0")
AS_ROOT = os.geteuid() == 0


def lhref(*args, user: str | None = None, umask: int | None = None, cwd=None) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    env.pop("LHREF_DEBUG", None)

    def become():
        if umask is not None:
            os.umask(umask)
        if user is not None:
            entry = pwd.getpwnam(user)
            os.setgid(entry.pw_gid)
            os.setuid(entry.pw_uid)

    return subprocess.run([sys.executable, "-B", "-m", "reference", *map(str, args)], capture_output=True,
                          cwd=cwd or ROOT, env=env, timeout=300, preexec_fn=become)


def one_error_line(proc, *fragments: str) -> str:
    err = proc.stderr.decode("utf-8", "replace")
    lines = err.strip().splitlines()
    assert proc.returncode == 2 and len(lines) == 1 and lines[0].startswith("lhref: error: "), (proc.returncode, err)
    for fragment in fragments:
        assert fragment in lines[0], (fragment, lines[0])
    return lines[0]


def null_device(folder: Path) -> Path:
    """A character device like /dev/null (major 1, minor 3) made in ``folder``, so no test risks the real one."""
    node = folder / "null"
    try:
        os.mknod(node, stat.S_IFCHR | 0o666, os.makedev(1, 3))
        with open(node, "wb") as probe:
            probe.write(b"probe")
    except (PermissionError, OSError) as exc:
        pytest.skip(f"cannot make a device node here: {exc}")
    return node


class FifoReader:
    """Reads everything written to a FIFO in a thread, so that a writer that opens it does not block."""

    def __init__(self, path: Path) -> None:
        os.mkfifo(path)
        self.path, self.data = path, b""
        self.thread = threading.Thread(target=self._read, daemon=True)
        self.thread.start()

    def _read(self) -> None:
        while True:  # one writer after another until a writer closes with something written
            with open(self.path, "rb") as pipe:
                self.data += pipe.read()
            if self.data:
                return

    def result(self) -> bytes:
        self.thread.join(60)
        return self.data


@pytest.mark.skipif(not AS_ROOT, reason="only root can replace a device node; as another user it was never at risk")
def test_a_device_output_is_written_through_and_stays_a_device(tmp_path):
    device = null_device(tmp_path)
    proc = lhref(*EXPORT, device)
    assert proc.returncode == 0, proc.stderr
    assert stat.S_ISCHR(os.lstat(device).st_mode)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["null"]  # no staging file left beside it


def nobody_can_run_python() -> bool:
    try:
        return subprocess.run([sys.executable, "-c", "import reference"], cwd=ROOT, capture_output=True,
                              preexec_fn=lambda: os.setuid(pwd.getpwnam("nobody").pw_uid)).returncode == 0
    except OSError:  # the interpreter itself is out of nobody's reach
        return False


def test_the_real_dev_null_as_an_ordinary_user_is_written_through(tmp_path):
    """As an ordinary user, /dev/null's folder is not writable: the write goes into the device, not beside it."""
    if AS_ROOT and not nobody_can_run_python():
        pytest.skip("this Python cannot be run by nobody (its files are root's alone); "
                    "test_check_output_path_needs_a_writable_device_not_its_folder covers the rule")
    proc = lhref(*EXPORT, "/dev/null", user="nobody" if AS_ROOT else None, cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert stat.S_ISCHR(os.lstat("/dev/null").st_mode)


def test_check_output_path_needs_a_writable_device_not_its_folder(monkeypatch):
    """The rule an ordinary user meets, in process: /dev is not writable, /dev/null is."""
    from reference.harness import files
    real_access = os.access
    monkeypatch.setattr(os, "access", lambda path, mode: False if str(path) == "/dev" else real_access(path, mode))
    assert str(files.check_output_path("/dev/null", "--out file")) == "/dev/null"
    monkeypatch.setattr(os, "access", lambda path, mode: False)
    with pytest.raises(files.InputError, match="not writable"):
        files.check_output_path("/dev/null", "--out file")


def test_a_fifo_output_is_written_through_and_stays_a_fifo(tmp_path):
    reader = FifoReader(tmp_path / "pipe")
    proc = lhref(*EXPORT, reader.path)
    assert proc.returncode == 0, proc.stderr
    assert reader.result().startswith(b"{") and reader.result().endswith(b"}\n")
    assert stat.S_ISFIFO(os.lstat(reader.path).st_mode)


def test_dev_stdout_as_an_output_writes_to_stdout(tmp_path):
    proc = lhref(*EXPORT, "/dev/stdout")
    assert proc.returncode == 0, proc.stderr
    assert b'"nodes"' in proc.stdout and stat.S_ISLNK(os.lstat("/dev/stdout").st_mode)


def test_a_recording_on_a_fifo_is_written_through_and_never_read(tmp_path):
    """--record appends to a regular file's earlier lines; a FIFO has none to read: it gets the new lines only."""
    reader = FifoReader(tmp_path / "record")
    proc = lhref(*TTA, "--record", reader.path)
    assert proc.returncode == 0, proc.stderr
    lines = reader.result().decode("utf-8").splitlines()
    assert lines and all(line.startswith("{") for line in lines)
    assert stat.S_ISFIFO(os.lstat(reader.path).st_mode)


@pytest.mark.skipif(not AS_ROOT, reason="a device node is made with mknod, which needs root")
def test_a_recording_on_a_device_does_not_read_the_device(tmp_path):
    """/dev/zero would never end: a recording there is written, never copied first."""
    zero = tmp_path / "zero"
    try:
        os.mknod(zero, stat.S_IFCHR | 0o666, os.makedev(1, 5))
        open(zero, "rb").close()
    except OSError as exc:
        pytest.skip(f"cannot make a device node here: {exc}")
    proc = lhref(*TTA, "--record", zero)
    assert proc.returncode == 0, proc.stderr
    assert stat.S_ISCHR(os.lstat(zero).st_mode)


def test_a_symlinked_output_keeps_the_link_and_replaces_its_target(tmp_path):
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    target = elsewhere / "scene.json"
    target.write_text("old\n", encoding="utf-8")
    target.chmod(0o640)
    link = tmp_path / "link.json"
    link.symlink_to(target)
    proc = lhref(*EXPORT, link)
    assert proc.returncode == 0, proc.stderr
    assert link.is_symlink() and os.readlink(link) == str(target)
    assert target.read_text(encoding="utf-8").startswith("{")
    assert stat.S_IMODE(target.stat().st_mode) == 0o640
    assert sorted(p.name for p in elsewhere.iterdir()) == ["scene.json"]


def test_a_dangling_symlink_output_creates_its_target(tmp_path):
    link = tmp_path / "link.json"
    link.symlink_to(tmp_path / "new.json")
    proc = lhref(*EXPORT, link)
    assert proc.returncode == 0, proc.stderr
    assert link.is_symlink() and (tmp_path / "new.json").read_text(encoding="utf-8").startswith("{")


@pytest.mark.parametrize("mode", [0o644, 0o600, 0o664, 0o755])
def test_an_overwritten_file_keeps_its_mode(tmp_path, mode):
    out = tmp_path / "scene.json"
    out.write_text("old\n", encoding="utf-8")
    out.chmod(mode)
    proc = lhref(*EXPORT, out, umask=0o077)
    assert proc.returncode == 0, proc.stderr
    assert stat.S_IMODE(out.stat().st_mode) == mode and out.read_text(encoding="utf-8").startswith("{")


@pytest.mark.parametrize("umask, mode", [(0o022, 0o644), (0o077, 0o600), (0o002, 0o664)])
def test_a_new_file_gets_the_umasks_mode(tmp_path, umask, mode):
    proc = lhref(*TTA, "--trace", tmp_path / "trace.json", "--record", tmp_path / "r.jsonl", umask=umask)
    assert proc.returncode == 0, proc.stderr
    for name in ("trace.json", "r.jsonl"):
        assert stat.S_IMODE((tmp_path / name).stat().st_mode) == mode, name


def test_a_recording_appended_to_keeps_its_mode(tmp_path):
    record = tmp_path / "r.jsonl"
    record.write_text("", encoding="utf-8")
    record.chmod(0o640)
    proc = lhref(*TTA, "--record", record, umask=0o077)
    assert proc.returncode == 0, proc.stderr
    assert stat.S_IMODE(record.stat().st_mode) == 0o640 and record.read_text(encoding="utf-8")


@pytest.mark.skipif(not AS_ROOT, reason="only root may write another user's file and keep its owner")
def test_root_overwriting_another_users_file_keeps_its_owner(tmp_path):
    nobody = pwd.getpwnam("nobody")
    out = tmp_path / "scene.json"
    out.write_text("old\n", encoding="utf-8")
    os.chown(out, nobody.pw_uid, nobody.pw_gid)
    proc = lhref(*EXPORT, out)
    assert proc.returncode == 0, proc.stderr
    assert (out.stat().st_uid, out.stat().st_gid) == (nobody.pw_uid, nobody.pw_gid)


@pytest.mark.parametrize("flag", ["--trace", "--svg", "--record"])
@pytest.mark.parametrize("path", ["", "sub/", "x.svg/"])
def test_a_path_that_cannot_name_a_file_is_refused_before_any_work(tmp_path, flag, path):
    (tmp_path / "sub").mkdir()
    proc = lhref(*TTA, flag, path, cwd=tmp_path)
    one_error_line(proc, flag)
    assert proc.stdout == b"" and sorted(p.name for p in tmp_path.iterdir()) == ["sub"]


def test_an_unwritable_device_is_refused_before_any_work(tmp_path):
    if AS_ROOT:
        proc = lhref(*EXPORT, "/dev/full", cwd=tmp_path)  # root may open it: the write itself fails, in one line
        one_error_line(proc, "/dev/full", "No space left on device")
    else:
        pytest.skip("an ordinary user has no device it cannot write to here")
