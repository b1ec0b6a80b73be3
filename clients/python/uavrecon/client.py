"""A client of uavrecon-server's ReconService (proto/uavrecon/v1/service.proto).

    from uavrecon import Client
    c = Client("127.0.0.1:50051", token=None)
    m = c.submit(spec_json_text, mission_id="demo")     # a complete spec: `uavrecon spec default`
    m = c.wait(m.name, progress=lambda e: print(e.metrics.sim_time_s))
    xyz, observations = c.fetch_cloud(m.name)           # numpy arrays
    r = c.compare(m.name, "missions/other")             # ICP fitness between the two clouds
"""

import json

import grpc
import numpy as np
from google.protobuf import json_format

from uavrecon.v1 import mission_pb2, service_pb2, service_pb2_grpc

__all__ = ["Client", "MissionFailed", "read_ply"]

_FINISHED = {mission_pb2.Mission.SUCCEEDED, mission_pb2.Mission.FAILED, mission_pb2.Mission.CANCELLED}
_PLY_TYPES = {"float": "<f4", "float32": "<f4", "double": "<f8", "float64": "<f8", "int": "<i4", "int32": "<i4",
              "uint": "<u4", "uint32": "<u4", "short": "<i2", "ushort": "<u2", "uchar": "u1", "uint8": "u1",
              "char": "i1", "int8": "i1"}


class MissionFailed(Exception):
    """wait(..., check=True) on a mission that did not succeed; `mission` is its last state."""

    def __init__(self, mission):
        super().__init__(f"{mission.name} ended {mission_pb2.Mission.State.Name(mission.state)}: {mission.error}")
        self.mission = mission


def _name(mission):
    return mission if mission.startswith("missions/") else "missions/" + mission


def _spec_message(spec):
    if isinstance(spec, mission_pb2.MissionSpec):
        return spec
    if isinstance(spec, dict):
        spec = json.dumps(spec)
    return json_format.Parse(spec, mission_pb2.MissionSpec())


def read_ply(data):
    """The vertices of a binary little-endian PLY file (bytes) as a numpy structured array
    with one field per vertex property (x, y, z, and observations or nx, ny, nz)."""
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode("ascii").splitlines()
    if not header or header[0] != "ply" or "format binary_little_endian 1.0" not in header:
        raise ValueError("not a binary little-endian PLY file")
    count, fields, in_vertex = 0, [], False
    for line in header:
        words = line.split()
        if words[:2] == ["element", "vertex"]:
            count, in_vertex = int(words[2]), True
        elif words and words[0] == "element":
            in_vertex = False
        elif in_vertex and words[:1] == ["property"] and len(words) == 3:
            fields.append((words[2], _PLY_TYPES[words[1]]))
    return np.frombuffer(data, dtype=np.dtype(fields), count=count, offset=end)


class Client:
    """ReconService over gRPC. `token`: a bearer token when the server has tokens;
    `root_certificates`: PEM bytes for a TLS server. Methods take "missions/ID" or "ID"."""

    def __init__(self, address="127.0.0.1:50051", token=None, root_certificates=None):
        if root_certificates is None:
            self._channel = grpc.insecure_channel(address)
        else:
            self._channel = grpc.secure_channel(address, grpc.ssl_channel_credentials(root_certificates))
        self._stub = service_pb2_grpc.ReconServiceStub(self._channel)
        self._metadata = [("authorization", "Bearer " + token)] if token else None

    def close(self):
        self._channel.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def submit(self, spec, mission_id="", labels=None, display_name=""):
        """Queues a mission; `spec` is a MissionSpec, its JSON text or a dict (complete, as
        `uavrecon spec default` prints it). Returns the Mission (PENDING)."""
        mission = mission_pb2.Mission(spec=_spec_message(spec), labels=labels or {})
        if display_name:
            mission.spec.display_name = display_name
        request = service_pb2.CreateMissionRequest(mission=mission, mission_id=mission_id)
        return self._stub.CreateMission(request, metadata=self._metadata)

    def get(self, mission):
        return self._stub.GetMission(service_pb2.GetMissionRequest(name=_name(mission)), metadata=self._metadata)

    def list(self, filter="", page_size=100):
        """Every mission matching `filter` (the server's List filter syntax), following pages."""
        missions, token = [], ""
        while True:
            page = self._stub.ListMissions(
                service_pb2.ListMissionsRequest(page_size=page_size, page_token=token, filter=filter),
                metadata=self._metadata)
            missions.extend(page.missions)
            token = page.next_page_token
            if not token:
                return missions

    def cancel(self, mission):
        return self._stub.CancelMission(service_pb2.CancelMissionRequest(name=_name(mission)), metadata=self._metadata)

    def watch(self, mission, after_sequence=0):
        """The mission's events (MissionEvent) from after `after_sequence`, live, until its
        completion event."""
        request = service_pb2.WatchMissionRequest(name=_name(mission), after_sequence=after_sequence)
        for event in self._stub.WatchMission(request, metadata=self._metadata):
            yield event
            if event.HasField("completion"):
                return

    def wait(self, mission, progress=None, check=False):
        """Watches until the mission ends, calling progress(event) for every event; returns
        the final Mission. With check=True raises MissionFailed unless it SUCCEEDED."""
        for event in self.watch(mission):
            if progress is not None:
                progress(event)
        final = self.get(mission)
        if check and final.state != mission_pb2.Mission.SUCCEEDED:
            raise MissionFailed(final)
        return final

    def fetch_artifact(self, mission, kind):
        """An artifact's bytes; `kind` is an ArtifactKind value or name ("METRICS_CSV")."""
        if isinstance(kind, str):
            kind = service_pb2.ArtifactKind.Value(kind)
        request = service_pb2.DownloadArtifactRequest(name=_name(mission), kind=kind)
        return b"".join(chunk.data for chunk in self._stub.DownloadArtifact(request, metadata=self._metadata))

    def fetch_cloud(self, mission, dense=False):
        """The mission's cloud as numpy arrays: SLAM's map (xyz float32 (N, 3), observations
        int32 (N,)), or with dense=True the dense model (xyz, normals, both float32 (N, 3))."""
        vertices = read_ply(self.fetch_artifact(mission, "DENSE_CLOUD_PLY" if dense else "CLOUD_PLY"))
        xyz = np.stack([vertices["x"], vertices["y"], vertices["z"]], axis=1)
        if dense:
            return xyz, np.stack([vertices["nx"], vertices["ny"], vertices["nz"]], axis=1)
        return xyz, vertices["observations"].astype(np.int32)

    def compare(self, mission, reference, max_correspondence_m=0.0):
        """ICP of one mission's cloud against another's (CompareMissionsResponse)."""
        request = service_pb2.CompareMissionsRequest(name=_name(mission), reference_name=_name(reference),
                                                     max_correspondence_m=max_correspondence_m)
        return self._stub.CompareMissions(request, metadata=self._metadata)
