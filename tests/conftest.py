"""Fixtures shared by the whole suite."""

from __future__ import annotations

import os
import shutil
import subprocess
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest


@pytest.fixture
def make_unwritable() -> Iterator[Callable[[Path], Path]]:
    """Make a folder (with what it holds) one nobody can create files in, root included (CI runs as root,
    which ignores permission bits): immutable with `chattr +i` (ext4, xfs, btrfs); where that is refused and
    we are not root, mode 0555. Skips only where neither holds. Undone at teardown."""
    done: list[tuple[Path, bool]] = []
    chattr = shutil.which("chattr")

    def make(folder: Path) -> Path:
        refused = chattr is None or subprocess.run([chattr, "+i", str(folder)], capture_output=True).returncode
        immutable = not refused
        if not immutable:
            if os.geteuid() == 0:
                pytest.skip("no immutable folder here (chattr +i refused) and root ignores permission bits")
            folder.chmod(0o555)
        done.append((folder, immutable))
        with pytest.raises(OSError):
            (folder / "probe").touch()
        return folder

    yield make
    for folder, immutable in done:
        if immutable:
            subprocess.run([chattr, "-i", str(folder)], check=True)
        else:
            folder.chmod(0o755)


@pytest.fixture
def unwritable_dir(tmp_path: Path, make_unwritable: Callable[[Path], Path]) -> Path:
    """An empty folder nobody can create files in (see make_unwritable)."""
    folder = tmp_path / "read-only"
    folder.mkdir()
    return make_unwritable(folder)
