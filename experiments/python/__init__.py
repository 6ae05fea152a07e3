"""evorof: evolving controllers of the experiment files in this process (docs/python.md).

run(experiment, out, seed=..., overrides={...}) runs an experiment file as `evorof run` does
(the same run directory: the same seed and overrides give the same fitness.csv) and returns
its summary as a dict; resume(directory) continues a stopped run; read_run(directory) reads a
run directory back into numpy arrays and dicts; Controller(path) steps a saved controller and
Organism(path) an evolved organism (best/organism.json) in one's own loop;
register_environment(name, factory) and register_fitness(name, function) add an environment
and a fitness function written in Python, run in this process by the engine. Every bad input
raises evorof.Error with the library's one-line message; a progress callable is called with a
dict after every generation; Ctrl-C stops a run as a KeyboardInterrupt at the end of the
generation under way.
"""
import csv as _csv
import json as _json
import os as _os
import tomllib as _tomllib
import warnings as _warnings

import numpy as _np

from ._evorof import (Agent, Brain, Controller, Error, Organism, register_environment,
                      register_fitness, resume_run, run_experiment)

__all__ = ["Agent", "Brain", "Controller", "Error", "Organism", "read_run",
           "register_environment", "register_fitness", "resume", "run"]


def _toml_value(value):
    # a Python value as the TOML text of `--set KEY=VALUE`
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(value)
    if isinstance(value, str):
        return _json.dumps(value)
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    raise Error(f"overrides: {value!r}: a value is a bool, number, string or list of them")


def _assignments(overrides):
    if overrides is None:
        return []
    if isinstance(overrides, dict):
        return [f"{key}={_toml_value(value)}" for key, value in overrides.items()]
    return [str(item) for item in overrides]


def _finish(outcome):
    code, summary, message = outcome
    if code != 0 and message:
        _warnings.warn(message, RuntimeWarning, stacklevel=3)
    return _json.loads(summary) if summary else {}


def run(experiment, out, seed=None, overrides=None, force=False, progress=None):
    """Runs the experiment file into the run directory `out`; returns summary.json as a dict.

    seed replaces [run] seed; overrides is a dict {"stop.max_evaluations": 500} or a list of
    "section.key=value" strings (`evorof run --set`); force replaces a run already in `out`;
    progress(stats) is called after every generation with generation, evaluations, best,
    island_mean, island_best and evaluations_per_second.
    """
    return _finish(run_experiment(str(experiment), str(out), seed, _assignments(overrides),
                                  bool(force), progress))


def resume(directory, progress=None):
    """Continues the run in `directory` from its checkpoint (`evorof run --resume`)."""
    return _finish(resume_run(str(directory), progress))


def _read_csv(path):
    # a CSV file of numbers as {column: float64 array}; empty cells (parents) kept as text
    with open(path, newline="") as f:
        rows = list(_csv.reader(f))
    if not rows:
        raise Error(f"{path}: empty file")
    header, body = rows[0], rows[1:]
    columns = {}
    for k, name in enumerate(header):
        cells = [row[k] for row in body]
        try:
            columns[name] = _np.array([float(c) for c in cells], dtype=_np.float64)
        except ValueError:
            columns[name] = cells
    return columns


def read_run(directory):
    """A run directory as Python values (docs/run-directory.md).

    Returns a dict: "config" (config.toml), "summary" (summary.json, None while running),
    "fitness" and "generations" ({column: array}: fitness.csv and generations.csv, numbers as
    float64 arrays, the parents column as strings), "best" ({file name: genome text} of best/).
    """
    directory = _os.fspath(directory)
    config_path = _os.path.join(directory, "config.toml")
    if not _os.path.isfile(config_path):
        raise Error(f"{directory}: not a run directory: no config.toml")
    with open(config_path, "rb") as f:
        config = _tomllib.load(f)
    summary = None
    summary_path = _os.path.join(directory, "summary.json")
    if _os.path.isfile(summary_path):
        with open(summary_path) as f:
            summary = _json.load(f)
    run_data = {"config": config, "summary": summary}
    for name in ("fitness", "generations"):
        path = _os.path.join(directory, name + ".csv")
        run_data[name] = _read_csv(path) if _os.path.isfile(path) else None
    best = {}
    best_dir = _os.path.join(directory, "best")
    if _os.path.isdir(best_dir):
        for name in sorted(_os.listdir(best_dir)):
            path = _os.path.join(best_dir, name)
            if _os.path.isfile(path):
                with open(path) as f:
                    best[name] = f.read()
    run_data["best"] = best
    return run_data
