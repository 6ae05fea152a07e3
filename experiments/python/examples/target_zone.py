#!/usr/bin/python3
"""A Scout driven into a target zone: docs/extending.md's worked example as one Python file.

Both modules together (docs/python.md): the environment builds a robot3d.World of the Scout
(models/scout.urdf) per episode and drives its wheels from the agent's brain; evorof's engine
evolves the ann controllers of experiments/xor.toml's [controller] table against it.
Inputs per 20 ms tick: the distance to the zone's centre (m) and the sine and cosine of its
bearing; outputs: the two wheel speeds, 0..1 mapped to -10..10 rad/s. Fitness: minus the
final distance (m); solved when the Scout ends inside the zone.

  PYTHONPATH=build/python /usr/bin/python3 experiments/python/examples/target_zone.py --out runs/tz-python
"""
import argparse
import math

import numpy as np

import evorof
import robot3d

SCOUT = "models/scout.urdf"
WHEEL_SPEED = 10.0  # rad/s, the Scout's wheel limit
STEPS_PER_TICK = 4  # of 5 ms


def ground_pose(world):
    """(x, y, heading) of the Scout's main link: m, m, rad from +x counter-clockwise."""
    x, y, _, w, qx, qy, qz = world.module_poses()[0]
    return x, y, math.atan2(2 * (w * qz + qx * qy), 1 - 2 * (qy * qy + qz * qz))


class TargetZone:
    """The zone: a disc of radius 0.1 m centred 0.3 m behind and 0.6 m to the right."""

    def __init__(self, seconds=5.0, target=(-0.3, -0.6), radius=0.1):
        self.model = robot3d.Model(SCOUT)
        self.ticks = int(round(seconds / (STEPS_PER_TICK * 0.005)))
        self.target, self.radius = np.array(target), radius

    def shape(self):
        return (3, 2)

    def metric_names(self):
        return ["final_distance_m"]

    def has_success_criterion(self):
        return True

    def observe(self, world):
        x, y, heading = ground_pose(world)
        dx, dy = self.target - (x, y)
        bearing = math.atan2(dy, dx) - heading
        return math.hypot(dx, dy), np.array([math.hypot(dx, dy), math.sin(bearing),
                                             math.cos(bearing)])

    def drive(self, brain, seed):
        """One episode of `brain`; the final distance to the zone's centre (m)."""
        world = robot3d.World(self.model, seed=seed)
        for _ in range(self.ticks):
            _, inputs = self.observe(world)
            left, right = (2 * np.clip(brain.step(inputs), 0, 1) - 1) * WHEEL_SPEED
            world.set_wheel_speeds(left, right)
            world.step(STEPS_PER_TICK)
            if world.diverged:
                return math.inf
        return self.observe(world)[0]

    def episode(self, agents, seed):
        distance = self.drive(agents[0].make_brain(), seed)
        return {"reported": -distance if math.isfinite(distance) else -1e9,
                "success": distance <= self.radius, "steps": self.ticks,
                "max_steps": self.ticks, "metrics": {"final_distance_m": distance}}


def run(out, seed=1, overrides=None, force=False):
    evorof.register_environment("python_target_zone", TargetZone)
    settings = {"environment.type": "python_target_zone", "fitness.function": "reported",
                "stop.fitness_threshold": -0.1, "stop.max_evaluations": 3000}
    settings.update(overrides or {})
    return evorof.run("experiments/xor.toml", out, seed=seed, overrides=settings, force=force)


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", required=True, help="the run directory")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--evaluations", type=int, default=3000)
    parser.add_argument("--force", action="store_true", help="replace a run in --out")
    args = parser.parse_args()
    summary = run(args.out, args.seed, {"stop.max_evaluations": args.evaluations}, args.force)
    print(f"solved {summary['solved']} after {summary['evaluations']} evaluations, "
          f"best final distance {-summary['best_fitness']:.3f} m")
