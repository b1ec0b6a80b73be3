#!/usr/bin/env python3
"""Test planners with one bad or checkable behaviour each, chosen by argv[1]:

  disconnect  answers two observations, then exits (status 5) without a word
  no-action   answers the first observation with an answer that sets no action
  slow        sleeps 3 s before its second answer (the spec's answer timeout is shorter)
  views OUT   after the take-off asks for a view through the object, one above the envelope
              and one that is fine; writes the outcomes it is told of to OUT (JSON), then done
"""
import json
import sys
import time

from google.protobuf import json_format

from uavrecon import planner as up
from uavrecon.v1 import planner_pb2


class Scripted(up.Planner):
    name = "scripted"

    def __init__(self, mode, out=None):
        self.mode, self.out = mode, out
        self.answers = 0
        self.outcomes = []
        self.sent = False

    def plan(self, obs):
        self.answers += 1
        if self.mode == "disconnect" and self.answers > 2:
            sys.exit(5)
        if self.mode == "no-action":
            return planner_pb2.PlannerAnswer()
        if self.mode == "slow" and self.answers == 2:
            time.sleep(3.0)
        if self.mode == "views":
            self.outcomes += [json_format.MessageToDict(o, preserving_proto_field_name=True) for o in obs.outcomes]
            if not obs.idle:
                return None
            if not self.sent:
                self.sent = True
                return up.tour([up.view(0.0, 0.0, 1.0, 0.0),          # through the object
                                up.view(4.0, 0.0, 50.0, 180.0),       # above the envelope
                                up.view(0.0, 4.0, 1.0, -90.0, 0.0, 2.0)])
            with open(self.out, "w") as f:
                json.dump(self.outcomes, f)
            return up.done("views checked")
        return None


if __name__ == "__main__":
    up.run(Scripted(sys.argv[1], sys.argv[2] if len(sys.argv) > 2 else None))
