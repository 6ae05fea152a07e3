"""The Python module evorof against `evorof run` and the run directory's format (docs/python.md).

Run by ctest (python_evorof) from the repository root with PYTHONPATH=build/python and
EVOROF_BIN=build/bin; by hand: PYTHONPATH=build/python /usr/bin/python3 -m pytest tests/python
"""
import json
import os
import subprocess

import numpy as np
import pytest

import evorof

BIN = os.environ.get("EVOROF_BIN", "build/bin")
XOR = "experiments/xor.toml"
SHORT = {"stop.max_evaluations": 1500, "evolution.islands": 2}


def cli_run(out, *args):
    result = subprocess.run([f"{BIN}/evorof", "run", XOR, "--out", str(out), "--quiet", *args],
                            capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    return json.loads(result.stdout.strip().splitlines()[-1])


@pytest.fixture(scope="module")
def xor_runs(tmp_path_factory):
    # the same seed and overrides from Python and from the command line
    base = tmp_path_factory.mktemp("runs")
    stats = []
    summary = evorof.run(XOR, base / "py", seed=5, overrides=SHORT, progress=stats.append)
    cli_summary = cli_run(base / "cli", "--seed", "5", "--set", "stop.max_evaluations=1500",
                          "--set", "evolution.islands=2")
    return base, summary, cli_summary, stats


def test_fitness_csv_is_the_command_lines(xor_runs):
    base, summary, cli_summary, _ = xor_runs
    for name in ("fitness.csv", "generations.csv", "config.toml"):
        assert (base / "py" / name).read_bytes() == (base / "cli" / name).read_bytes(), name
    for key in ("evaluations", "generations", "solved", "best_fitness", "seed", "stop_reason"):
        assert summary[key] == cli_summary[key], key


def test_progress_is_called_every_generation(xor_runs):
    _, summary, _, stats = xor_runs
    assert [s["generation"] for s in stats] == list(range(len(stats)))
    assert len(stats) >= summary["generations"] - 1
    assert all(len(s["island_mean"]) == 2 for s in stats)
    evaluations = [s["evaluations"] for s in stats]
    assert evaluations == sorted(evaluations) and evaluations[-1] <= summary["evaluations"]


def test_read_run(xor_runs):
    base, summary, _, _ = xor_runs
    run = evorof.read_run(base / "py")
    assert run["summary"] == json.loads((base / "py" / "summary.json").read_text())
    assert run["config"]["run"]["seed"] == 5
    assert run["config"]["stop"]["max_evaluations"] == 1500
    fitness = run["fitness"]
    rows = len(fitness["evaluation"])
    # one row per evaluation, numbered 1..n
    np.testing.assert_array_equal(fitness["evaluation"], np.arange(1, rows + 1))
    assert fitness["fitness"].dtype == np.float64 and fitness["fitness"].shape == (rows,)
    assert np.max(fitness["fitness"]) == pytest.approx(summary["best_fitness"], rel=1e-15)
    assert isinstance(fitness["parents"], list) and fitness["parents"][0] == ""
    assert set(run["generations"]) >= {"generation", "island", "mean", "best", "best_ever"}
    assert "island-0.genome" in run["best"] and "island-1.genome" in run["best"]


def test_resume_of_a_finished_run_is_its_summary(xor_runs):
    base, summary, _, _ = xor_runs
    assert evorof.resume(base / "py") == json.loads((base / "py" / "summary.json").read_text())


def test_controller_steps_as_evorof_replay(xor_runs):
    base = xor_runs[0]
    genome = base / "py" / "best" / "island-0.genome"
    controller = evorof.Controller(str(genome))
    assert controller.type == "ann" and controller.inputs == 2 and controller.outputs == 1
    replay = subprocess.run([f"{BIN}/evorof", "replay", str(genome), "--inputs",
                             "experiments/xor_inputs.csv"], capture_output=True, text=True,
                            check=True).stdout.strip().splitlines()
    assert replay[0] == "step,y0"
    expected = [float(line.split(",")[1]) for line in replay[1:]]
    inputs = np.loadtxt("experiments/xor_inputs.csv", delimiter=",", skiprows=1)
    # step by step without a reset between rows, as the replay steps its brain
    outputs = [controller.step(row) for row in inputs]
    assert all(o.shape == (1,) for o in outputs)
    assert [o[0] for o in outputs] == expected


def test_bad_input_is_one_line_error(tmp_path, xor_runs):
    cases = [
        (lambda: evorof.run("missing.toml", tmp_path / "a"), "missing.toml"),
        (lambda: evorof.run(XOR, tmp_path / "b", overrides={"stop.max_evaluation": 5}),
         "did you mean `max_evaluations`?"),
        (lambda: evorof.run(XOR, xor_runs[0] / "py"), "already holds a run"),
        (lambda: evorof.Controller(str(tmp_path / "none.genome")), "none.genome"),
        (lambda: evorof.Controller("experiments/xor.toml"), "experiments/xor.toml"),
        (lambda: evorof.Controller(str(xor_runs[0] / "py" / "best" / "island-0.genome"))
         .step(np.zeros(3)), "expected an array of shape (2,), one per input"),
        (lambda: evorof.Controller(str(xor_runs[0] / "py" / "best" / "island-0.genome"))
         .step(np.array([0.0, np.nan])), "non-finite input 1"),
        (lambda: evorof.resume(tmp_path), "not a run directory"),
        (lambda: evorof.read_run(tmp_path), "not a run directory"),
    ]
    for call, message in cases:
        with pytest.raises(evorof.Error) as error:
            call()
        assert message in str(error.value)
        assert "\n" not in str(error.value)


def test_an_exception_in_progress_stops_the_run(tmp_path):
    def stop(stats):
        if stats["generation"] == 2:
            raise KeyError("enough")
    with pytest.raises(KeyError, match="enough"):
        evorof.run(XOR, tmp_path / "r", seed=1, overrides=SHORT, progress=stop)
    summary = json.loads((tmp_path / "r" / "summary.json").read_text())
    assert summary["stop_reason"] == "error"
    # resumed from its checkpoint it ends as the run that was not stopped
    resumed = evorof.resume(tmp_path / "r")
    whole = evorof.run(XOR, tmp_path / "whole", seed=1, overrides=SHORT)
    assert resumed["evaluations"] == whole["evaluations"]
    assert (tmp_path / "r" / "fitness.csv").read_bytes() == \
        (tmp_path / "whole" / "fitness.csv").read_bytes()


def load_xor_example():
    return load_example("xor")


@pytest.mark.parametrize("seed", [2, 9])
def test_python_xor_solves_as_the_builtin_xor(tmp_path, seed):
    # the same records, the same evolution: the same evaluations to solve, the same rows
    example = load_xor_example()
    python = example.run(tmp_path / "py", seed=seed)
    builtin = evorof.run(XOR, tmp_path / "cpp", seed=seed)
    assert python["solved"] and builtin["solved"]
    assert python["evaluations"] == builtin["evaluations"]
    assert python["solved_at_evaluation"] == builtin["solved_at_evaluation"]
    assert (tmp_path / "py" / "fitness.csv").read_bytes() == \
        (tmp_path / "cpp" / "fitness.csv").read_bytes()


class Broken:
    """An environment whose episodes return what the case says."""

    def __init__(self, record):
        self.record = record

    def shape(self):
        return (2, 1)

    def episode(self, agents, seed):
        if callable(self.record):
            return self.record(agents)
        return self.record


@pytest.mark.parametrize("record, message", [
    ({"error": [1.0]}, "episode(): error: unknown record key (did you mean `errors`?)"),
    ({"reported": 1.0, "steps": "many"}, "steps"),
    ([{"reported": 1.0}, {"reported": 2.0}], "returned 2 records for 1 agents"),
    ({"damping_sum": float("nan")}, "damping_sum: non-finite value"),
    (lambda agents: agents[0].make_brain().step(np.zeros(5)), "expected an array of shape (2,)"),
])
def test_a_wrong_python_environment_is_one_line_error(tmp_path, record, message):
    evorof.register_environment("python_broken", lambda: Broken(record))
    with pytest.raises((evorof.Error, RuntimeError, TypeError)) as error:
        evorof.run(XOR, tmp_path / "r", overrides={"environment.type": "python_broken",
                                                   "fitness.function": "reported"})
    assert message in str(error.value)
    assert "\n" not in str(error.value)


def test_an_agent_outlives_its_episode_only_as_an_error(tmp_path):
    kept = []

    def keep(agents):
        kept.append(agents[0])
        return {"reported": 1.0}
    evorof.register_environment("python_keep", lambda: Broken(keep))
    evorof.run(XOR, tmp_path / "r", overrides={"environment.type": "python_keep",
                                               "fitness.function": "reported",
                                               "stop.max_evaluations": 30})
    with pytest.raises(evorof.Error, match="its episode has ended"):
        kept[0].make_brain()


def test_a_builtin_name_is_refused():
    with pytest.raises(evorof.Error, match=r"^register_environment\(\): xor: a built-in "
                                           r"environment has this name$"):
        evorof.register_environment("xor", object)
    with pytest.raises(evorof.Error, match="a built-in fitness function has this name"):
        evorof.register_fitness("xor_neat", abs)


def test_a_python_environment_in_forked_workers_gives_the_same_run(tmp_path):
    # workers are forked processes running the Python environment: the same rows as one process
    example = load_xor_example()
    islands = {"evolution.islands": 2}
    one = example.run(tmp_path / "one", seed=4, overrides=islands)
    two = example.run(tmp_path / "two", seed=4, overrides=dict(islands, **{"environment.workers": 2}))
    assert one["evaluations"] == two["evaluations"]
    assert (tmp_path / "one" / "fitness.csv").read_bytes() == \
        (tmp_path / "two" / "fitness.csv").read_bytes()


@pytest.fixture(scope="module")
def caterpillar_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("caterpillar") / "run"
    evorof.run("experiments/caterpillar_cpg.toml", out, overrides={"stop.max_generations": 1})
    return out


def test_an_organism_steps_as_replay_organism(caterpillar_run):
    organism = evorof.Organism(str(caterpillar_run / "best" / "organism.json"))
    replay = subprocess.run([f"{BIN}/evorof", "replay-organism", str(caterpillar_run)],
                            capture_output=True, text=True, check=True)
    expected = json.loads(replay.stdout.strip().splitlines()[-1])
    assert organism.modules == expected["modules"]
    organism.tick(organism.window_ticks)
    # one evaluation window from the spawn: the replay's displacement to the last digit
    assert organism.displacement() == expected["displacement_m"]
    assert organism.time == pytest.approx(expected["duration_s"], abs=organism.tick_s)
    assert organism.center_of_mass().shape == (3,) and organism.joint_positions().shape == (5,)
    organism.reset()
    assert organism.time == 0
    organism.tick(organism.window_ticks)
    assert organism.displacement() == expected["displacement_m"]


def test_a_file_of_the_wrong_kind_is_one_line_error(caterpillar_run, tmp_path):
    best = caterpillar_run / "best"
    not_json = tmp_path / "organism.json"
    not_json.write_text("{")
    cases = [
        (lambda: evorof.Organism(str(best / "island-0.genome")), "island-0.genome"),
        (lambda: evorof.Organism(str(not_json)), "organism.json: not JSON"),
        (lambda: evorof.Organism(str(caterpillar_run / "summary.json")), "summary.json"),
        (lambda: evorof.Controller(str(best / "organism.json")), "organism.json"),
        (lambda: evorof.Organism(str(tmp_path / "missing.json")), "missing.json"),
    ]
    for call, message in cases:
        with pytest.raises(evorof.Error) as error:
            call()
        assert message in str(error.value)
        assert "\n" not in str(error.value)


def test_log_lines_go_to_python_logging_not_the_terminal(tmp_path, caplog, capfd):
    import logging
    with caplog.at_level(logging.INFO, logger="evorof"):
        evorof.run(XOR, tmp_path / "r", seed=1, overrides={"stop.max_evaluations": 100})
    lines = [r for r in caplog.records if r.name == "evorof.engine"]
    assert any(r.getMessage().startswith(f"experiment {XOR} -> ") and r.levelno == logging.INFO
               for r in lines)
    out, err = capfd.readouterr()
    assert out == "" and err == ""


def load_example(name):
    import importlib.util
    spec = importlib.util.spec_from_file_location(name, f"experiments/python/examples/{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


class ConstantBrain:
    def __init__(self, outputs):
        self.outputs = np.array(outputs)

    def step(self, inputs):
        assert inputs.shape == (3,)
        return self.outputs


def test_the_python_target_zone_drives_a_scout(tmp_path):
    example = load_example("target_zone")
    env = example.TargetZone()
    start = float(np.hypot(*env.target))
    # outputs 0.5: both wheels held at 0 rad/s, the Scout stays where it is (it settles on its
    # wheels and creeps by a few centimetres in the 5 s)
    assert env.drive(ConstantBrain([0.5, 0.5]), seed=1) == pytest.approx(start, abs=0.05)
    # full speed ahead (+x) from the origin takes it away from a zone behind it
    assert env.drive(ConstantBrain([1.0, 1.0]), seed=1) > start + 1.0
    summary = example.run(tmp_path / "a", seed=1, overrides={"stop.max_evaluations": 600})
    again = example.run(tmp_path / "b", seed=1, overrides={"stop.max_evaluations": 600})
    assert summary == dict(again, wall_time_s=summary["wall_time_s"])
    assert summary["solved"]
    fitness = evorof.read_run(tmp_path / "a")["fitness"]
    solving = summary["solved_at_evaluation"] - 1
    assert fitness["final_distance_m"][solving] <= env.radius
    assert fitness["fitness"][solving] == -fitness["final_distance_m"][solving]
