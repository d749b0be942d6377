"""Atomic outputs: files are written into a staging directory and moved into place at the end.

A run that fails or is interrupted (Ctrl-C) leaves the previous outputs untouched: nothing is
moved until every file of the step has been written, and each move is an atomic os.replace on
the same file system.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from contextlib import contextmanager
from pathlib import Path

from bladegen.errors import CaseError


@contextmanager
def staged_outputs(out_dir: str | Path):
    """Yield a temporary directory; on success move its files into out_dir, else discard them."""
    out_dir = Path(out_dir)
    try:
        out_dir.mkdir(parents=True, exist_ok=True)
        staging = Path(tempfile.mkdtemp(prefix=".staging-", dir=out_dir))
    except OSError as error:
        what = "it is a file" if out_dir.is_file() else error.strerror or str(error)
        raise CaseError(f"{out_dir}: cannot write the outputs there ({what}); choose another output "
                        f"directory (--out)") from None
    try:
        yield staging
        for item in sorted(staging.iterdir()):
            os.replace(item, out_dir / item.name)
    finally:
        shutil.rmtree(staging, ignore_errors=True)
