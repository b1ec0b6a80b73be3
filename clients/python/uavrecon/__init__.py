"""uavrecon's Python package: a client of the reconstruction service and the base class of
external planners (docs/planner-api.md).

    from uavrecon import Client                   # submit, watch, list, fetch clouds, compare
    from uavrecon.planner import Planner, run     # bring your own planner

The protocol's message classes are generated from proto/uavrecon/v1 at build time into
uavrecon.v1 (mission_pb2, service_pb2, planner_pb2 and their _grpc modules); `make build`
lays the whole package out in build/python, which is what PYTHONPATH should name.
"""

from uavrecon.client import Client, MissionFailed, read_ply
from uavrecon.planner import Observation, Planner, run

__all__ = ["Client", "MissionFailed", "Observation", "Planner", "read_ply", "run"]
