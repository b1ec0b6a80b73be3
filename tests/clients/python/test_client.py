"""The client package against a real uavrecon-server (issue 21): an EXTERNAL mission driven
by the Python helix through the server, round-tripped with submit, watch, list, fetch and
compare; and the attach refusals."""
import sys
import threading

import grpc
import numpy as np
import pytest

from conftest import EXAMPLES, short_spec
from uavrecon import Client
from uavrecon import planner as up
from uavrecon.v1 import mission_pb2

sys.path.insert(0, str(EXAMPLES))
from helix_planner import HelixPlanner  # noqa: E402


def test_the_client_round_trips_an_external_mission_and_compares_it_with_the_built_in(server):
    external_spec = short_spec(strategy="EXTERNAL")
    helix_spec = short_spec(strategy="HELIX")
    with Client(server) as client:
        external = client.submit(external_spec, mission_id="ext", labels={"planner": "python"})
        builtin = client.submit(helix_spec, mission_id="ref")
        closing = {}
        planner = threading.Thread(
            target=lambda: closing.setdefault("c", up.run(HelixPlanner(), address=server, mission=external.name)))
        planner.start()
        events = []
        final = client.wait(external.name, progress=events.append, check=True)
        planner.join(timeout=60)
        reference = client.wait(builtin.name, check=True)

        assert closing["c"].state == mission_pb2.Mission.SUCCEEDED
        assert final.summary.termination_reason == mission_pb2.PLANNER_DONE
        assert final.summary.external_planner_name == "python-helix"
        assert any(e.HasField("metrics") for e in events)
        assert events[-1].HasField("completion")

        xyz, observations = client.fetch_cloud(external.name)
        assert xyz.shape == (final.summary.map_points, 3) and xyz.dtype == np.float32
        assert observations.shape == (final.summary.map_points,) and observations.min() >= 1
        ref_xyz, _ = client.fetch_cloud(builtin.name)
        assert np.array_equal(xyz, ref_xyz)  # the same bytes through the server too

        names = {m.name for m in client.list()}
        assert {"missions/ext", "missions/ref"} <= names
        assert b"sim_time_s" in client.fetch_artifact("ext", "METRICS_CSV")
        comparison = client.compare("ext", "ref")
        assert comparison.icp_fitness == pytest.approx(1.0)
        assert reference.summary.sim_time_s == final.summary.sim_time_s


def test_an_attach_to_an_unknown_or_built_in_mission_is_refused(server):
    with pytest.raises(grpc.RpcError) as unknown:
        up.run(HelixPlanner(), address=server, mission="missions/nope")
    assert unknown.value.code() == grpc.StatusCode.NOT_FOUND
    with Client(server) as client:
        helix = client.submit(short_spec(strategy="HELIX"), mission_id="builtin")
        with pytest.raises(grpc.RpcError) as built_in:
            up.run(HelixPlanner(), address=server, mission=helix.name)
        assert built_in.value.code() == grpc.StatusCode.FAILED_PRECONDITION
        assert "not EXTERNAL" in built_in.value.details()
        client.cancel(helix.name)
