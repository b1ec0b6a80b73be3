"""Shared set-up of the Python package's tests: the built CLI and server (UAVRECON_CLI,
UAVRECON_SERVER_BIN, set by CTest), a short mission spec, and a server on a loopback port."""
import json
import os
import re
import subprocess
import sys
import time
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[3]
EXAMPLES = REPO / "clients" / "python" / "examples"
CLI = os.environ.get("UAVRECON_CLI", str(REPO / "build" / "client" / "uavrecon"))
SERVER = os.environ.get("UAVRECON_SERVER_BIN", str(REPO / "build" / "server" / "uavrecon-server"))


def short_spec(**planner_fields):
    """The default spec cut to a mission of about 45 sim s: a small camera, one helix
    rotation over 1.5 m, no dense model."""
    spec = json.loads(subprocess.run([CLI, "spec", "default"], check=True, capture_output=True, text=True).stdout)
    spec["camera"]["width_px"] = 320
    spec["camera"]["height_px"] = 240
    spec["dense"]["enabled"] = False
    planner = spec["planner"]
    planner["helix_height_m"] = 1.5
    planner["baseline_helix_rotations"] = 1.0
    planner["initial_helix_rotations"] = 0.5
    planner["termination"]["max_mission_time_s"] = 60.0
    spec["limits"]["max_sim_time_s"] = 90.0
    planner.update(planner_fields)
    return spec


def python_command(script, *args):
    """A shell command running `script` with Debian's python3 and the built package."""
    quoted = " ".join(f"'{a}'" for a in args)
    return f"'{sys.executable}' '{script}' {quoted}"


def run_embedded(tmp_path, spec, name, planner=None, command=None, extra=(), threads=1):
    """`uavrecon run` of `spec` into tmp_path/name; returns (exit code, summary dict or None,
    stderr)."""
    spec_path = tmp_path / f"{name}.json"
    spec_path.write_text(json.dumps(spec))
    out = tmp_path / name
    argv = [CLI, "run", "--spec", str(spec_path), "--out", str(out), "--threads", str(threads), "--json"]
    if planner:
        argv += ["--planner", planner]
    if command:
        argv += ["--planner-command", command]
    argv += list(extra)
    done = subprocess.run(argv, capture_output=True, text=True, timeout=600)
    summary = json.loads(done.stdout) if done.stdout.strip() else None
    return done.returncode, summary, done.stderr


@pytest.fixture
def server(tmp_path):
    """A uavrecon-server on ephemeral loopback ports; yields its gRPC address."""
    log = open(tmp_path / "server.log", "w")
    process = subprocess.Popen([SERVER, "--data-dir", str(tmp_path / "data"), "--grpc-address", "127.0.0.1:0",
                                "--http-address", "127.0.0.1:0", "--workers", "2", "--mission-threads", "1"],
                               stderr=log, stdout=log)
    address = None
    for _ in range(600):
        text = (tmp_path / "server.log").read_text()
        found = re.search(r"uavrecon-server listening on (127\.0\.0\.1:\d+)", text)
        if found:
            address = found.group(1)
            break
        time.sleep(0.05)
    assert address, (tmp_path / "server.log").read_text()
    yield address
    process.terminate()
    process.wait(timeout=60)
    log.close()
