#!/usr/bin/env python3
"""The 10-rotation helix baseline (thesis Table 5.1) as an external planner: after the
mission's take-off, one helix of planner.baseline_helix_rotations over planner.helix_height_m
at planner.helix_pitch_deg, then done. It gives the same bytes as the built-in HELIX for the
same spec and seed (tests/clients/python/test_planner.py checks it).

    uavrecon run --spec spec.json --planner external \
        --planner-command "python3 clients/python/examples/helix_planner.py" --out out/
"""
from uavrecon import planner as up


class HelixPlanner(up.Planner):
    name = "python-helix"
    flown = False

    def plan(self, obs):
        if not obs.idle:
            return up.keep_going()  # the take-off, or the helix, is still flying
        if not self.flown:
            self.flown = True
            p = self.session.planner
            return up.helix(p.baseline_helix_rotations, p.helix_height_m, p.helix_pitch_deg)
        return up.done("helix flown")


if __name__ == "__main__":
    up.run(HelixPlanner())
