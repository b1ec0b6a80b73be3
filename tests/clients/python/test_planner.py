"""The external planner protocol end to end through `uavrecon run --planner external`
(issue 21): the Python helix against the built-in one, and the documented outcome of each
kind of bad planner."""
import json
import os
import re
import socket
import subprocess
import sys

from conftest import CLI, EXAMPLES, python_command, run_embedded, short_spec

SCRIPTED = __import__("pathlib").Path(__file__).parent / "planners" / "scripted_planner.py"


def test_the_python_helix_flies_the_same_bytes_as_the_built_in_helix(tmp_path):
    spec = short_spec()
    code_c, built_in, err_c = run_embedded(tmp_path, spec, "cpp", planner="helix")
    assert code_c == 0, err_c
    code_p, external, err_p = run_embedded(tmp_path, spec, "python", planner="external",
                                           command=python_command(EXAMPLES / "helix_planner.py"))
    assert code_p == 0, err_p
    for name in ["cloud.ply", "trajectory_true.tum", "trajectory_est.tum", "metrics.csv", "nbvs.csv"]:
        assert (tmp_path / "python" / name).read_bytes() == (tmp_path / "cpp" / name).read_bytes(), name
    for field in ["termination_reason", "sim_time_s", "map_points", "recall", "precision", "ate_rmse_m",
                  "path_length_m", "energy_j", "keyframes"]:
        assert external.get(field) == built_in.get(field), field
    assert external["termination_reason"] == "PLANNER_DONE"
    assert external["external_planner_name"] == "python-helix"
    assert external["planner_done_reason"] == "helix flown"
    # `uavrecon compare` sets them side by side, naming what flew each.
    compared = subprocess.run([CLI, "compare", str(tmp_path / "python"), str(tmp_path / "cpp")],
                              capture_output=True, text=True, check=True).stdout
    assert re.search(r"strategy +EXTERNAL: python-helix +HELIX", compared), compared
    assert "ICP fitness of A against B (thesis 2.4, d_max 0.10 m): 1.0000" in compared
    # The lockstep reads the map where the built-in planners do: two mission threads too.
    code_2, _, err_2 = run_embedded(tmp_path, spec, "python2", planner="external", threads=2,
                                    command=python_command(EXAMPLES / "helix_planner.py"))
    assert code_2 == 0, err_2
    for name in ["cloud.ply", "trajectory_true.tum", "metrics.csv"]:
        assert (tmp_path / "python2" / name).read_bytes() == (tmp_path / "cpp" / name).read_bytes(), name


def test_a_planner_that_disconnects_fails_the_mission_naming_it(tmp_path):
    code, summary, err = run_embedded(tmp_path, short_spec(), "gone", planner="external",
                                      command=python_command(SCRIPTED, "disconnect"))
    assert code == 3, err
    assert summary["termination_reason"] == "PLANNER_FAILED"
    assert "tick 3" in summary["message"]
    assert "disconnected" in summary["message"] or "exited with status 5" in summary["message"]


def test_an_answer_without_an_action_fails_the_mission_with_the_reason(tmp_path):
    code, summary, err = run_embedded(tmp_path, short_spec(), "garbage", planner="external",
                                      command=python_command(SCRIPTED, "no-action"))
    assert code == 3, err
    assert summary["termination_reason"] == "PLANNER_FAILED"
    assert "sets no action" in summary["message"]


def test_a_planner_slower_than_the_answer_timeout_fails_the_mission(tmp_path):
    spec = short_spec()
    spec["planner"]["external"]["answer_timeout_s"] = 1.0
    code, summary, err = run_embedded(tmp_path, spec, "slow", planner="external",
                                      command=python_command(SCRIPTED, "slow"))
    assert code == 3, err
    assert summary["termination_reason"] == "PLANNER_FAILED"
    assert "no answer (planner.external.answer_timeout_s) within 1 s" in summary["message"]
    assert summary["sim_time_s"] <= 2.0 + 1e-9  # sim time stood still while it waited


def test_a_planner_command_that_never_attaches_fails_the_mission(tmp_path):
    code, summary, err = run_embedded(tmp_path, short_spec(), "absent", planner="external", command="exit 4")
    assert code == 3, err
    assert summary["termination_reason"] == "PLANNER_FAILED"
    assert "did not attach: the planner command exited with status 4" in summary["message"]


def test_an_external_spec_without_a_planner_is_bad_input(tmp_path):
    code, summary, err = run_embedded(tmp_path, short_spec(), "none", planner="external")
    assert code == 2
    assert "--planner-command" in err


def test_views_into_the_object_or_out_of_the_envelope_are_refused_and_reported(tmp_path):
    out = tmp_path / "outcomes.json"
    code, summary, err = run_embedded(tmp_path, short_spec(), "views", planner="external",
                                      command=python_command(SCRIPTED, "views", out))
    assert code == 0, err
    assert summary["termination_reason"] == "PLANNER_DONE"
    assert not summary.get("collisions")
    outcomes = json.loads(out.read_text())
    refused = {o.get("index", 0): o["reason"] for o in outcomes if o["kind"] == "REFUSED"}
    reached = [o.get("index", 0) for o in outcomes if o["kind"] == "REACHED"]
    assert set(refused) == {0, 1}
    assert "planner.external.min_standoff_m" in refused[0]
    assert "max_z_m" in refused[1]
    assert reached == [2]
    nbvs = (tmp_path / "views" / "nbvs.csv").read_text().splitlines()
    assert len(nbvs) == 2  # the header and the one view flown


def test_the_random_views_example_flies_and_comes_home(tmp_path):
    spec = short_spec()
    spec["limits"]["max_sim_time_s"] = 240.0
    code, summary, err = run_embedded(
        tmp_path, spec, "random", planner="external",
        command=python_command(EXAMPLES / "random_views_planner.py", "--rounds", "1", "--views", "2"))
    assert code == 0, err
    assert summary["termination_reason"] == "PLANNER_DONE"
    assert summary["external_planner_name"] == "python-random-views"
    assert summary["nbv_count"] >= 2


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_a_run_can_wait_for_a_planner_started_by_hand(tmp_path):
    spec_path = tmp_path / "spec.json"
    spec_path.write_text(json.dumps(short_spec()))
    run = subprocess.Popen([CLI, "run", "--spec", str(spec_path), "--out", str(tmp_path / "out"), "--threads", "1",
                            "--planner", "external", "--planner-listen", f"127.0.0.1:{free_port()}", "--json"],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    seen = []
    for line in run.stderr:  # the spec's warnings, then the line saying how to attach
        seen.append(line)
        if line.startswith("waiting for a planner"):
            break
    found = dict(re.findall(r"(UAVRECON_PLANNER_\w+)=(\S+)", seen[-1]))
    assert set(found) == {"UAVRECON_PLANNER_ADDRESS", "UAVRECON_PLANNER_MISSION", "UAVRECON_PLANNER_TOKEN"}, seen
    # Without the run's token the attach is refused; with it the helix flies.
    wrong = subprocess.run([sys.executable, str(EXAMPLES / "helix_planner.py")], capture_output=True, text=True,
                           env={**os.environ, **found, "UAVRECON_PLANNER_TOKEN": "not-the-token"})
    assert wrong.returncode != 0 and "UNAUTHENTICATED" in wrong.stderr
    planner = subprocess.run([sys.executable, str(EXAMPLES / "helix_planner.py")], capture_output=True, text=True,
                             env={**os.environ, **found}, timeout=300)
    assert planner.returncode == 0, planner.stderr
    out, err = run.communicate(timeout=300)
    assert run.returncode == 0, err
    assert json.loads(out)["external_planner_name"] == "python-helix"


def test_a_listen_address_off_loopback_is_refused(tmp_path):
    code, _, err = run_embedded(tmp_path, short_spec(), "exposed", planner="external",
                                extra=["--planner-listen", "0.0.0.0:5"])
    assert code == 2
    assert "--planner-listen must be a loopback address" in err
