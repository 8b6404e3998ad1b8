"""The code version every output records: `git describe --always --dirty` of the checkout
that holds this package ("unknown" outside a git checkout). The checkout's own
configuration is read with core.fsmonitor off, so no hook of the checkout runs."""
import subprocess
from pathlib import Path

CHECKOUT = Path(__file__).resolve().parents[1]


def code_version() -> str:
    try:
        p = subprocess.run(["git", "-c", "core.fsmonitor=false", "-C", str(CHECKOUT), "describe", "--always",
                            "--dirty"], capture_output=True, text=True, timeout=30)
        return p.stdout.strip() or "unknown"
    except (OSError, subprocess.SubprocessError):
        return "unknown"
