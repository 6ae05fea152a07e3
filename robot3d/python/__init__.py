"""robot3d: modular robot organisms simulated in C++ (docs/python.md).

Model(path) loads a URDF morphology; World(morphologies, arena=..., seed=...) builds a world
of one or several robots; world.step(n) takes n physics steps in C++. Arrays are float64 numpy
arrays in SI units (m, rad, s), one row per joint, module or sensor in the order of
Model.joints, Model.modules and Model.ir_sensors. Every bad input raises robot3d.Error with the
library's one-line message (file, line, element).
"""
import json as _json

from ._robot3d import Error, Model, Video, World, check_json

__all__ = ["Error", "Model", "Video", "World", "check"]


def check(path, strict=False, engine="ode"):
    """What `robot3d check PATH` reports, as a dict: counts, total_mass (kg), descriptors."""
    return _json.loads(check_json(str(path), strict, engine))
