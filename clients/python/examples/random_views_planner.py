#!/usr/bin/env python3
"""A simple planner beyond the helix: after the take-off, one helix of
planner.initial_helix_rotations to map the object, then rounds of random views on the polar
cylinder, each looking at the axis from a random bearing and height within the mapped part,
preferring bearings where the sparse map is thin. Returns home when `rounds` are flown.
Deterministic for a given mission seed.

    uavrecon run --spec spec.json --planner external \
        --planner-command "python3 clients/python/examples/random_views_planner.py" --out out/
"""
import argparse
import math

import numpy as np

from uavrecon import planner as up


class RandomViewsPlanner(up.Planner):
    name = "python-random-views"

    def __init__(self, rounds=3, views_per_round=4, sectors=12):
        self.rounds, self.views_per_round, self.sectors = rounds, views_per_round, sectors
        self.stage = "first-helix"
        self.flown_rounds = 0

    def start(self, session):
        self.rng = np.random.default_rng(session.seed)

    def plan(self, obs):
        if not obs.idle:
            return None
        p = self.session.planner
        if self.stage == "first-helix":
            self.stage = "views"
            return up.helix(p.initial_helix_rotations, p.helix_height_m, p.helix_pitch_deg)
        if self.stage == "views" and self.flown_rounds < self.rounds:
            self.flown_rounds += 1
            if self.flown_rounds == self.rounds:
                self.stage = "back-to-cylinder"
            return up.tour(self._views(obs, p))
        if self.stage == "back-to-cylinder":
            # The return flies along the polar cylinder: end the last round on it.
            self.stage = "return"
            end = obs.planned_end_m
            bearing = math.atan2(end[1], end[0])
            return up.tour([self._on_cylinder(p, bearing, max(end[2], p.initial_height_m), p.helix_pitch_deg, 0.0)])
        if self.stage == "return":
            self.stage = "home"
            return up.return_to_start()
        return up.done(f"{self.flown_rounds} rounds of random views flown")

    def _views(self, obs, p):
        xyz = obs.map_xyz_m
        inside = xyz[(np.hypot(xyz[:, 0], xyz[:, 1]) < p.polar_radius_m - p.crop_box.radial_margin_m)
                     & (xyz[:, 2] > p.crop_box.min_z_m)]
        top = float(np.percentile(inside[:, 2], 98)) if len(inside) else p.initial_height_m + p.helix_height_m
        bearings = np.arctan2(inside[:, 1], inside[:, 0]) if len(inside) else np.zeros(0)
        counts = np.histogram(bearings, bins=self.sectors, range=(-math.pi, math.pi))[0]
        weights = 1.0 / (1.0 + counts)
        end = obs.planned_end_m
        bearing = math.atan2(end[1], end[0])
        z = float(end[2])
        views = []
        for _ in range(self.views_per_round):
            sector = self.rng.choice(self.sectors, p=weights / weights.sum())
            target = -math.pi + (sector + self.rng.random()) * 2 * math.pi / self.sectors
            target_z = float(self.rng.uniform(p.initial_height_m, max(p.initial_height_m, top)))
            # Along the cylinder, not across it: a straight chord between far bearings would
            # pass near the object (the mission refuses legs within its standoff).
            turn = math.remainder(target - bearing, 2 * math.pi)
            steps = max(1, math.ceil(abs(turn) / math.radians(15)))
            for k in range(1, steps + 1):
                b = bearing + turn * k / steps
                zk = z + (target_z - z) * k / steps
                last = k == steps
                views.append(self._on_cylinder(p, b, zk, p.nbv_pitch_deg, p.dwell_time_s if last else 0.0))
            bearing, z = target, target_z
        return views

    @staticmethod
    def _on_cylinder(p, bearing, z, pitch_deg, dwell_s):
        r = p.polar_radius_m
        return up.view(r * math.cos(bearing), r * math.sin(bearing), z, math.degrees(bearing + math.pi), pitch_deg,
                       dwell_s)


if __name__ == "__main__":
    arguments = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    arguments.add_argument("--rounds", type=int, default=3, help="rounds of random views")
    arguments.add_argument("--views", type=int, default=4, help="views per round")
    options = arguments.parse_args()
    up.run(RandomViewsPlanner(rounds=options.rounds, views_per_round=options.views))
