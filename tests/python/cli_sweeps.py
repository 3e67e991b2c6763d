"""The Python tests' shared set-up: the coordinator named on the command line, running it,
and small real sweeps into one DB in a temporary folder (local workers on loopback, a DDS
domain and a service of the test's own)."""

import os
import subprocess
import sys
import tempfile


def coordinator_from_argv() -> str:
    """Returns the dpw-coordinator executable given as the first argument (taken off
    sys.argv, so that unittest does not see it) or $DPW_COORDINATOR; "" when neither."""
    return sys.argv.pop(1) if len(sys.argv) > 1 else os.environ.get("DPW_COORDINATOR", "")


def run_cli(coordinator: str, *args) -> str:
    """Runs `coordinator ARGS` and returns its stdout; AssertionError with its stderr when it
    exits non-zero."""
    r = subprocess.run([coordinator, *args], capture_output=True, text=True, timeout=120)
    if r.returncode != 0:
        raise AssertionError(f"dpw-coordinator {' '.join(args)} exited {r.returncode}: "
                             f"{r.stderr}")
    return r.stdout


def run_sweeps(coordinator: str, specs: dict, prefix: str, domain: str):
    """Checks `coordinator`, then runs every spec of `specs` (name → TOML text) with two
    local workers into one DB in a new temporary folder. Returns (folder, db path)."""
    if not coordinator or not os.access(coordinator, os.X_OK):
        raise RuntimeError(f"no dpw-coordinator executable given (got {coordinator!r})")
    d = tempfile.mkdtemp(prefix=f"dpw-{prefix}-")
    db = os.path.join(d, "results.db")
    for name, text in specs.items():
        spec = os.path.join(d, name + ".toml")
        with open(spec, "w") as f:
            f.write(text)
        run_cli(coordinator, "sweep", spec, "--db", db, "--local-workers", "2", "--domain",
                domain, "--service", f"{prefix}-{os.getpid()}", "--quiet")
    return d, db
