#!/usr/bin/env python3
"""Thesis figure 8.6, from Python: one X80 goes round a C-shaped concave
obstacle to the goal behind it with the velocity potential, where an
artificial potential field stops inside the C. The third path is a
controller written here in Python (head for the goal, turn away from what
the sonars see ahead): a purely reactive rule, and as trapped as the
field.

    PYTHONPATH=build/python python3 examples/python/concave_obstacle.py [OUT.png]
"""
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import formation  # noqa: E402


class Sidestep:
    """Heads for the goal; turns left, slowing, when a forward sonar reads
    anything nearer than 0.6 m."""

    def decide(self, obs):
        x, y, theta = obs.pose
        gx, gy = obs.goal
        error = math.atan2(gy - y, gx - x) - theta
        error = math.atan2(math.sin(error), math.cos(error))
        ahead = obs.ranges[(np.abs(obs.bearings) < 0.7) & obs.hits]
        near = ahead.min() if ahead.size else math.inf
        if near < 0.6:
            return (0.1 * near, 0.5)
        return (0.3 * max(0.0, math.cos(error)), 1.2 * error)


def path(scenario, controllers=None):
    """The robot's positions, one a step, until the run ends."""
    sim = formation.Simulation(scenario, controllers=controllers)
    points = [sim.poses[0, :2].copy()]
    while not sim.done:
        sim.step()
        points.append(sim.poses[0, :2].copy())
    return np.array(points), sim.metrics()


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "concave_obstacle.png"
    runs = [
        ("velocity potential", formation.load("thesis/ch8-concave"), None, "#0072B2", "-"),
        ("Sidestep (Python)", formation.load("thesis/ch8-concave", set={"sim.max_time": 120}),
         {"x80": Sidestep()}, "#009E73", "-"),
        ("artificial potential field", formation.load("thesis/ch8-concave", set={"controller.type": "apf",
                                                                                 "sim.max_time": 120}),
         None, "#D55E00", "--"),
    ]
    fig, ax = plt.subplots(figsize=(8, 6.4))
    scn = runs[0][1]
    for poly in scn.polygons:
        ax.fill(poly[:, 0], poly[:, 1], color="0.35")
    ax.plot(*scn.goal, marker="*", markersize=16, color="gold", markeredgecolor="k", linestyle="none", label="goal")
    for label, scenario, controllers, colour, style in runs:
        xy, m = path(scenario, controllers)
        outcome = (f"arrived at {m['robots'][0]['arrival_time']:.1f} s" if m["all_arrived"]
                   else f"not arrived ({m['stop_reason']})")
        ax.plot(xy[:, 0], xy[:, 1], style, color=colour, linewidth=2.5, label=f"{label}: {outcome}")
        print(f"{label}: {outcome}, path {m['robots'][0]['path_length']:.2f} m, "
              f"{m['obstacle_collisions']} contacts")
    x0, y0, x1, y1 = scn.bounds
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title("A concave obstacle (thesis figure 8.6)")
    ax.legend(loc="lower left", fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
