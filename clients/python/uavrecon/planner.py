"""External planners (issue 21, docs/planner-api.md).

Subclass Planner, override plan(), and call run(MyPlanner()). The mission sends an
observation at every planner tick and waits for the answer (sim time stands still meanwhile);
plan() returns one of the answers built by the functions below, or None to keep going.

    from uavrecon import planner as up

    class Helix(up.Planner):
        name = "python-helix"
        def plan(self, obs):
            if obs.phase != "WAIT":
                return None                      # the take-off (or the helix) is still flying
            if not getattr(self, "flown", False):
                self.flown = True
                p = self.session.planner
                return up.helix(p.baseline_helix_rotations, p.helix_height_m, p.helix_pitch_deg)
            return up.done("helix flown")

    up.run(Helix())   # address, mission and token from UAVRECON_PLANNER_* (set by `uavrecon run`)
"""

import os
import queue

import grpc
import numpy as np

from uavrecon.v1 import mission_pb2, planner_pb2, planner_pb2_grpc

__all__ = [
    "Observation", "Planner", "run", "keep_going", "view", "tour", "helix", "return_to_start",
    "done",
]


class Observation:
    """One planner tick, as the mission saw it. `raw` is the PlannerObservation message."""

    def __init__(self, message):
        self.raw = message
        self.tick = message.tick
        self.sim_time_s = message.sim_time_s
        self.phase = mission_pb2.FlightPhase.Name(message.phase)
        self.tracking = mission_pb2.TrackingState.Name(message.tracking)
        p = message.estimated_position_m
        self.position_m = np.array([p.x, p.y, p.z])
        # The map as sent: every map_stride-th of map_points_total points.
        self.map_points_total = message.map_points_total
        self.map_xyz_m = np.asarray(message.map_xyz_m, dtype=np.float32).reshape(-1, 3)
        self.map_observations = np.asarray(message.map_observations, dtype=np.int32)
        self.outcomes = list(message.view_outcomes)
        self.refused = [o for o in self.outcomes if o.kind == planner_pb2.PlannerViewOutcome.REFUSED]
        self.reached = [o for o in self.outcomes if o.kind == planner_pb2.PlannerViewOutcome.REACHED]
        self.planned_until_s = message.planned_until_s
        e = message.planned_end
        self.planned_end_m = np.array([e.position_m.x, e.position_m.y, e.position_m.z])
        self.planned_end_yaw_deg = e.yaw_deg
        self.pending_views = message.pending_views

    @property
    def idle(self):
        """True when nothing is left to fly (the mission says WAIT)."""
        return self.phase == "WAIT"


class Planner:
    """Base class of a planner: override plan(). `session` (a PlannerSession message: the
    planner spec, the camera, the vehicle's collision radius, the start) is set before the
    first plan(); start() and finish() may be overridden to see the session and the closing."""

    name = "python-planner"
    session = None

    def start(self, session):
        """Called once with the PlannerSession before the first observation."""

    def plan(self, observation):
        """Returns the answer to `observation` (an Observation): keep_going() or None, tour(),
        helix(), return_to_start() or done()."""
        raise NotImplementedError("override Planner.plan")

    def finish(self, closing):
        """Called once with the PlannerClosing (how the mission ended)."""


def keep_going():
    return planner_pb2.PlannerAnswer(keep_going=planner_pb2.KeepGoing())


def view(x_m, y_m, z_m, yaw_deg, pitch_deg=0.0, dwell_s=0.0):
    return planner_pb2.PlannerView(position_m=mission_pb2.Vector3(x=x_m, y=y_m, z=z_m), yaw_deg=yaw_deg,
                                   pitch_deg=pitch_deg, dwell_s=dwell_s)


def tour(views):
    return planner_pb2.PlannerAnswer(tour=planner_pb2.ViewTour(views=list(views)))


def helix(rotations, height_m, pitch_deg):
    return planner_pb2.PlannerAnswer(
        helix=planner_pb2.HelixMotion(rotations=rotations, height_m=height_m, pitch_deg=pitch_deg))


def return_to_start():
    return planner_pb2.PlannerAnswer(return_to_start=planner_pb2.ReturnToStart())


def done(reason=""):
    return planner_pb2.PlannerAnswer(done=planner_pb2.PlannerDone(reason=reason))


def _channel(address, root_certificates):
    if root_certificates is None:
        return grpc.insecure_channel(address)
    return grpc.secure_channel(address, grpc.ssl_channel_credentials(root_certificates))


def run(planner, address=None, mission=None, token=None, root_certificates=None):
    """Attaches `planner` to `mission` on the server at `address` and answers every
    observation until the mission closes the stream. The arguments default to the
    environment's UAVRECON_PLANNER_ADDRESS, UAVRECON_PLANNER_MISSION and
    UAVRECON_PLANNER_TOKEN. Returns the PlannerClosing (state, termination reason, error), or
    None when the stream ended without one. Raises grpc.RpcError when the server refuses the
    attach (unknown mission, another planner attached, bad token)."""
    address = address or os.environ["UAVRECON_PLANNER_ADDRESS"]
    mission = mission or os.environ["UAVRECON_PLANNER_MISSION"]
    token = token if token is not None else os.environ.get("UAVRECON_PLANNER_TOKEN", "")
    outgoing = queue.Queue()
    outgoing.put(planner_pb2.PlannerMessage(
        attach=planner_pb2.PlannerAttach(mission=mission, planner_name=planner.name)))

    def requests():
        while True:
            message = outgoing.get()
            if message is None:
                return
            yield message

    metadata = [("authorization", "Bearer " + token)] if token else None
    closing = None
    with _channel(address, root_certificates) as channel:
        stub = planner_pb2_grpc.PlannerLinkStub(channel)
        responses = stub.Connect(requests(), metadata=metadata)
        try:
            for message in responses:
                kind = message.WhichOneof("kind")
                if kind == "session":
                    planner.session = message.session
                    planner.start(message.session)
                elif kind == "observation":
                    answer = planner_pb2.PlannerAnswer()
                    chosen = planner.plan(Observation(message.observation))
                    answer.CopyFrom(chosen if chosen is not None else keep_going())
                    answer.tick = message.observation.tick
                    outgoing.put(planner_pb2.PlannerMessage(answer=answer))
                elif kind == "closing":
                    closing = message.closing
                    planner.finish(closing)
        finally:
            outgoing.put(None)
    return closing
