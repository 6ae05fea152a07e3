#!/usr/bin/python3
"""Every fenced shell command of README.md and docs/*.md runs, or is marked here as not run.

A shell command is a line of a ```sh (```bash, ```shell) block, lines ending in a backslash
joined, comments dropped, or a `$ ` line of a ```console block. A block without a language
holding a line that starts like a command (build/bin/, tools/, cmake ...) is an error: label
it sh, or text for a synopsis. Each command must have its entry in COMMANDS below, and each
entry its command in the docs, so neither rots:

  RUN               run as written; exit code 0
  RUN, "ARGS"       run with ARGS appended (documented shortening: later flags win, e.g.
                    --set stop.max_generations=2 after the docs' own --set); exit code 0
  EXIT, N           run as written; exit code N (the docs show the error)
  AS, "COMMAND"     run COMMAND instead (the same check without touching the checkout)
  MPI_RUN[, "ARGS"] as RUN when the build has MPI (--mpi ON, CMake's EVOROF_MPI) and mpirun
                    is installed; otherwise printed as skipped, saying why
  SKIP, "REASON"    not run (hours of benchmarks, another build, placeholders)

The commands of each file run in order, as a reader would type them, in a scratch copy of the
repository (experiments/, models/, morphologies/, tools/, the engine-defaults files of
tests/evorof/engine/defaults/, the external environments of tests/evorof/wrapper/, the Python
examples of experiments/python/examples/; build/ a link to the build tree),
runs/ emptied between files.

  docs_commands_test.py SOURCE_DIR BUILD_DIR [--mpi ON|OFF] [--list]
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

RUN, EXIT, AS, SKIP, MPI_RUN = "run", "exit", "as", "skip", "mpi"
SHORT_ORGANISM = "--set stop.max_generations=2 --quiet"
SHORT_CA = ("--set stop.max_evaluations=20 --set environment.evaluation_s=1.0 "
            "--set environment.recovery_s=0.2 --set environment.replay_s=2.0 "
            "--set environment.replay_starts=2 --set environment.validation_s=0.5 --quiet")
SHORT_TZ = "--set stop.max_evaluations=20 --quiet"
SHORT_PAIR = ("--set stop.max_evaluations=40 --set environment.episode_s=1.0 "
              "--set environment.replay_s=2.0 --set environment.replay_starts=2 --quiet")
PAIR_SWEEP = "the four treatments x 10 seeds take an hour (docs/applications.md): by hand"
SHORT_VIDEO = "--size 320x240"
BENCHMARK = "hours of benchmark runs (docs/benchmarks.md): by hand"
MPI = ("needs an MPI build, mpirun and the ranks it names: test evorof_cli_mpi runs the same "
       "commands on 1, 2 and 3 ranks (or skips them without MPI)")
COMMANDS = {
    "README.md": [
        ("tools/run", SKIP, "installs packages and builds: CI runs tools/test on a fresh machine"),
        ("tools/test", SKIP, "this is CI itself"),
        ("build/bin/evorof run experiments/xor.toml --out runs/xor", RUN),
        ("build/bin/evorof run experiments/pole_double_nonmarkov.toml --seed 7 --set stop.max_evaluations=50000",
         RUN, "--set stop.max_evaluations=500 --quiet"),
        ("build/bin/evorof run experiments/target_zone.toml --out runs/target_zone", RUN, SHORT_TZ),
        ("build/bin/evorof run experiments/collision_avoidance.toml --out runs/ca", RUN, SHORT_CA),
        ("build/bin/evorof replay-run runs/ca --video runs/ca/best.mp4", RUN, SHORT_VIDEO),
        ("build/bin/evorof run experiments/coordinated_pair.toml --out runs/pair", RUN, SHORT_PAIR),
        ("build/bin/evorof replay-run runs/pair --video runs/pair/best.mp4", RUN, SHORT_VIDEO),
        ("tools/pair_table runs/pair-sweep --seeds", SKIP, "needs the sweep's runs: " + PAIR_SWEEP),
        ("build/bin/evorof run --resume runs/xor", RUN),
        ("build/bin/evorof run experiments/xor.toml --out runs/xor --force", RUN, "--quiet"),
        ("build/bin/evorof replay runs/xor/best/champion.genome --inputs experiments/xor_inputs.csv", RUN),
        ("tools/plot_fitness runs/xor --out runs/xor/fitness.png", RUN),
        ("tools/benchmark_neuroevolution --seeds 20", RUN, "--seeds 1 --tasks xor"),
        ("tools/mpirun -np 4 build/bin/evorof run experiments/xor.toml --set evolution.islands=8 --out runs/xor-mpi",
         MPI_RUN),
        ("build/bin/evorof run experiments/caterpillar_cpg.toml --seed 3 --out runs/cat3", RUN, SHORT_ORGANISM),
        ("build/bin/evorof run experiments/hexapod_cpg.toml --set environment.mode='\"on-line\"'", RUN,
         SHORT_ORGANISM),
        ("build/bin/evorof run experiments/caterpillar_cpg.toml --set environment.morphology='\"morphologies/snake.urdf\"'",
         RUN, SHORT_ORGANISM),
        ("build/bin/evorof run experiments/caterpillar_cpg.toml --set controller.type='\"sine\"' --out runs/sine",
         RUN, SHORT_ORGANISM),
        ("build/bin/evorof run experiments/mixed_cpg.toml --out runs/mixed", RUN, SHORT_ORGANISM),
        ("build/bin/evorof replay-organism runs/cat3 --video runs/cat3/best.mp4", RUN, SHORT_VIDEO),
        ("build/bin/evorof replay-organism runs/cat3 --engine mujoco", RUN),
        ("tools/plot_fitness runs/cat3 && tools/plot_hinges runs/cat3", RUN),
        ("build/bin/evorof sweep SWEEP.toml --out runs/sweep --jobs 2", SKIP,
         "SWEEP.toml stands for a sweep file (docs/comparisons.md; test evorof_cli_sweep)"),
        ("PYTHONPATH=build/python /usr/bin/python3 experiments/python/examples/xor.py --out runs/xor-python", RUN),
        ("build/bin/robot3d check morphologies/hexapod.urdf", RUN),
        ("build/bin/robot3d run morphologies/caterpillar.urdf --controller sine --phase-lag 120 --csv runs/cat.csv", RUN),
        ("build/bin/robot3d bench morphologies/caterpillar.urdf", RUN, "--duration 1"),
        ("build/bin/robot3d run morphologies/caterpillar.urdf --engine mujoco", RUN, "--duration 1"),
        ("build/bin/robot3d export morphologies/caterpillar.urdf --mjcf runs/caterpillar.xml", RUN),
        ("tools/plot_trajectory runs/cat.csv --out runs/cat.png", RUN),
        ("build/bin/robot3d run morphologies/caterpillar.urdf --duration 20 --video runs/cat.mp4", AS,
         "build/bin/robot3d run morphologies/caterpillar.urdf --duration 2 --video runs/cat.mp4 "
         + SHORT_VIDEO),
        ("build/bin/robot3d run morphologies/hexapod.urdf --filmstrip runs/hex.png --every 1", RUN),
        ("build/bin/robot3d view morphologies/caterpillar.urdf --duration 20 --out runs/cat.html", RUN),
        ("tools/build_morphology", AS, "tools/build_morphology --check"),
        ("tools/build_morphology --random 20 --modules 6 --seed 1", RUN),
    ],
    "docs/applications.md": [
        ("build/bin/evorof run experiments/collision_avoidance.toml --seed 1 --out runs/ca1", RUN, SHORT_CA),
        ("build/bin/evorof replay-run runs/ca1 --video runs/ca1/best.mp4", RUN, SHORT_VIDEO),
        ("build/bin/evorof replay-run runs/ca1 --arena models/arenas/boxes.arena", RUN),
        ("tools/plot_trajectory runs/ca1/best/trajectory.csv --arena models/arenas/maze.arena --out runs/ca1/trajectory.png",
         RUN),
        ("tools/plot_fitness runs/ca1 --metric collisions_per_min --out runs/ca1/collisions.png", RUN),
        ("build/bin/evorof run experiments/coordinated_pair.toml --seed 1 --out runs/pair1", RUN, SHORT_PAIR),
        ("build/bin/evorof replay-run runs/pair1 --video runs/pair1/best.mp4", RUN, SHORT_VIDEO),
        ("tools/plot_trajectory runs/pair1/best/trajectory.csv --arena models/arenas/pair.arena --panels 4 "
         "--label Backbone --label Scout --out runs/pair1/trajectory.png", RUN),
        ("tools/plot_fitness runs/pair1 --generation-best --out runs/pair1/fitness.png", RUN),
        ("nice build/bin/evorof sweep experiments/comparisons/coordinated_pair.toml --out runs/pair-sweep --jobs 2",
         SKIP, PAIR_SWEEP),
        ("tools/pair_table runs/pair-sweep --seeds", SKIP, "needs the sweep's runs: " + PAIR_SWEEP),
    ],
    "docs/benchmarks.md": [
        ("tools/benchmark_neuroevolution --seeds 20 --markdown", RUN, "--seeds 1 --tasks pole_single"),
        ("tools/benchmark_neuroevolution --seeds 20 --first-seed 21 --markdown", RUN,
         "--seeds 1 --tasks xor"),
        ("tools/benchmark_neuroevolution --tasks pole_double_markov_cma,pole_double_nonmarkov_cma "
         "--seeds 20 --markdown", RUN, "--seeds 1 --tasks pole_double_markov_cma"),
        ("tools/benchmark_neuroevolution --tasks pole_double_markov_cma,pole_double_nonmarkov_cma "
         "--seeds 20 --first-seed 21 --markdown", RUN, "--seeds 1 --tasks pole_double_markov_cma"),
        ("tools/benchmark_neuroevolution --defaults --tasks pole_double_external,xor --seeds 6 --set "
         "'selection.type=\"cma_es\"' --set evolution.exploitation_generations=1000000", RUN,
         "--seeds 1 --tasks xor"),
        ("tools/benchmark_neuroevolution --defaults --seeds 6 --set 'selection.type=\"cma_es\"' --set "
         "evolution.exploitation_generations=1000000 --set selection.structures=3 --set "
         "'selection.on_stall=\"explore\"'", RUN, "--seeds 1 --tasks pole_double_markov"),
        ("build/tests/evorof_search_test --gtest_filter='CmaEs.Converges*'", SKIP,
         "a test binary of the build tree: ctest runs it as CmaEs.ConvergesInTheEvaluationsOf..."),
        ("EVOROF_BUILD=build tools/benchmark_locomotion --seeds 5 --failure", SKIP, BENCHMARK),
        ("build/bin/evorof run experiments/caterpillar_cpg.toml --set environment.mode=on-line "
         "--set environment.settle_ticks=100 --set environment.failure_module=2 "
         "--set environment.failure_window=150", RUN, "--set environment.failure_window=1 "
         "--set stop.max_generations=2 --quiet"),
    ],
    "docs/distributed.md": [
        ("tools/mpirun -np 4 build/bin/evorof run experiments/xor.toml --set evolution.islands=8 --out runs/xor-mpi",
         MPI_RUN),
        ("tools/mpi_scaling experiments/caterpillar_cpg.toml --ranks 1,2 --repeats 5 --set stop.max_generations=8 "
         "--set evolution.population=40 --set selection.offspring=40", RUN,
         "--repeats 1 --set stop.max_generations=2"),
        ("tools/mpi_scaling experiments/target_zone.toml --ranks 1,2 --repeats 5 --set evolution.islands=4 "
         "--set stop.fitness_threshold=inf --set stop.max_evaluations=480", RUN,
         "--repeats 1 --set stop.max_evaluations=40"),
        ("mpirun --hostfile hosts.txt -np 32 build/bin/evorof run experiments/caterpillar_cpg.toml --out /shared/runs/cat",
         SKIP, "needs a cluster: 32 ranks on the hosts of a hostfile"),
        ("sbatch --ntasks 64 tools/evorof.sbatch run experiments/caterpillar_cpg.toml runs/cat-64", SKIP,
         "needs Slurm (test evorof_cli_mpi runs tools/evorof.sbatch outside Slurm)"),
        ("sbatch --ntasks 64 tools/evorof.sbatch resume runs/cat-64", SKIP, "needs Slurm"),
        ("sbatch --ntasks 16 tools/evorof.sbatch sweep experiments/comparisons/coordinated_pair.toml runs/pair-sweep",
         SKIP, "needs Slurm"),
        ("tools/mpirun -np 8 build/bin/evorof sweep experiments/comparisons/coordinated_pair.toml --out runs/pair-sweep --jobs 2",
         SKIP, MPI + "; " + PAIR_SWEEP),
    ],
    "docs/configuration.md": [
        ("tools/benchmark_neuroevolution --defaults --seeds 10 --jobs 1 --markdown", RUN,
         "--seeds 1 --tasks xor"),
    ],
    "docs/controllers.md": [
        ("tools/benchmark_neuroevolution --tasks xor,pole_double_markov,pole_double_nonmarkov --seeds 20",
         SKIP, BENCHMARK),
        ("tools/benchmark_neuroevolution --tasks xor,pole_single,pole_double_markov --seeds 20 "
         "--set 'controller.type=\"snn\"'", RUN, "--tasks xor --seeds 1"),
    ],
    "docs/extending.md": [
        ("build/bin/evorof run experiments/target_zone.toml --set environment.robot=models/backbone.urdf",
         EXIT, 2),
        ("build/bin/evorof run experiments/target_zone.toml --out runs/target_zone", RUN, SHORT_TZ),
        ("build/bin/evorof run experiments/target_zone.toml --set fitness.function=metric:time_in_zone_s "
         "--set stop.fitness_threshold=2.0 --out runs/target_zone_time", RUN, SHORT_TZ),
        ("build/bin/evorof run experiments/target_zone.toml --set environment.target_name=behind "
         "--out runs/target_zone_behind", RUN, SHORT_TZ),
        ("build/bin/evorof run experiments/target_zone.toml --set environment.robot=models/activewheel.urdf "
         "--out runs/target_zone_aw", RUN, SHORT_TZ),
        ("build/bin/evorof run experiments/target_zone.toml --set environment.ir_inputs=true "
         "--out runs/target_zone_ir", RUN, SHORT_TZ),
        ("build/bin/evorof run experiments/target_zone.toml --set environment.workers=2 "
         "--out runs/target_zone_w2", RUN, SHORT_TZ),
    ],
    "docs/locomotion.md": [
        ("build/bin/evorof run experiments/caterpillar_cpg.toml --set controller.type='\"sine\"' --seed 1 --out runs/sine-1",
         RUN, SHORT_ORGANISM),
        ("build/bin/evorof run experiments/mixed_cpg.toml --seed 1 --out runs/mixed-1", RUN,
         SHORT_ORGANISM),
        ("build/bin/evorof run experiments/caterpillar_cpg.toml --seed 1 --out runs/cat-mujoco-1 "
         "--set environment.simulation.engine='\"mujoco\"'", RUN, SHORT_ORGANISM),
        ("build/bin/evorof replay-organism runs/cat-mujoco-1 --engine ode", RUN),
    ],
    "docs/models.md": [
        ("tools/build_morphology --random 20 --modules 6 --seed 1 --out runs/random", RUN),
        ("tools/build_morphology --random 5 --modules 8 --seed 2 --types backbone", RUN),
    ],
    "docs/performance.md": [
        ("tools/benchmark_python --repeat 15", RUN, "--repeat 1 --steps 100"),
        ("tools/benchmark_python_environment --repeat 5", RUN, "--repeat 1 --evaluations 300"),
        ("cmake --build build --target network_benchmark", SKIP, "a build: CI builds everything"),
        ("build/bin/network_benchmark --benchmark_repetitions=5 --benchmark_report_aggregates_only=true",
         SKIP, BENCHMARK),
        ("cmake --build build --target robot3d_mujoco_benchmark", SKIP, "a build: CI builds everything"),
        ("build/bin/robot3d_mujoco_benchmark --repeat 5 --duration 10 --iterations N", SKIP,
         "N stands for a number; a benchmark"),
        ("ctest --test-dir build -L slow -R robot3d_faster_than_mujoco", SKIP, "a slow test, by hand"),
        ("for jobs in 2 1 2 1; do", SKIP, BENCHMARK),
        ("rm -rf /tmp/q$jobs && /usr/bin/time -f \"jobs $jobs: %e s wall, %U+%S s CPU\" build/bin/evorof "
         "sweep experiments/comparisons/morphologies_quick.toml --out /tmp/q$jobs --jobs $jobs --quiet",
         SKIP, BENCHMARK),
        ("done", SKIP, BENCHMARK),
        ("cmake --build build --target render_benchmark", SKIP, "a build: CI builds everything"),
        ("build/bin/robot3d bench morphologies/caterpillar.urdf --duration 100 --engine ode", AS,
         "build/bin/robot3d bench morphologies/caterpillar.urdf --duration 1 --engine mujoco"),
        ("tools/benchmark_scale --sizes 10,30,100 --engines ode,mujoco --duration 1", SKIP,
         "a benchmark (the 100-module caterpillar is refused on MuJoCo: exit 2, as the text says)"),
        ("tools/benchmark_scale --out runs/scale", RUN, "--sizes 3,20 --duration 0.25"),
        ("cmake --build build --target robot3d_bare_ode_benchmark", SKIP, "a build: CI builds everything"),
        ("build/bin/robot3d_bare_ode_benchmark --repeat 3 --duration 5 morphologies/caterpillar.urdf "
         "tests/robot3d/data/chain7.urdf morphologies/hexapod.urdf models/scout.urdf", AS,
         "build/bin/robot3d_bare_ode_benchmark --repeat 1 --duration 0.2 morphologies/caterpillar.urdf "
         "morphologies/hexapod.urdf models/scout.urdf"),
        ("perf record -F 2000 -o perf.data -- build/bin/evorof run experiments/caterpillar_cpg.toml "
         "--out /tmp/cat --quiet", SKIP, "a profile (perf, root): by hand"),
        ("perf report -i perf.data --no-children --sort dso,sym", SKIP, "reads the profile above"),
        ("for n in 6 8 10 15 200; do build/bin/robot3d bench tests/robot3d/data/chain7.urdf --duration 20 "
         "--iterations $n; done", AS,
         "for n in 6 200; do build/bin/robot3d bench morphologies/caterpillar.urdf --duration 1 --iterations $n; done"),
        ("build/bin/render_benchmark --benchmark_filter='BM_RenderMorphology|BM_RenderFrame'", SKIP, BENCHMARK),
        ("build/bin/render_benchmark --benchmark_filter='BM_RunWithVideo20s|BM_Video20s/0'", SKIP, BENCHMARK),
    ],
    "docs/python.md": [
        ("PYTHONPATH=build/python /usr/bin/python3 -c \"import robot3d; "
         "print(robot3d.check('morphologies/caterpillar.urdf')['total_mass'])\"", RUN),
        ("cmake --install build --prefix /usr/local", AS,
         "cmake --install build --prefix runs/usr-local >/dev/null && "
         "PYTHONPATH=$(echo runs/usr-local/lib/python3.*/dist-packages) /usr/bin/python3 -c "
         "'import robot3d, evorof; robot3d.World(\"morphologies/caterpillar.urdf\").step(10)'"),
        ("PYTHONPATH=build/python /usr/bin/python3 experiments/python/examples/xor.py --out runs/xor-python", RUN),
        ("PYTHONPATH=build/python /usr/bin/python3 experiments/python/examples/target_zone.py --out runs/tz-python",
         RUN, "--evaluations 200"),
    ],
    "docs/reliability.md": [
        ("tools/build sanitize", SKIP, "another build (clang, ASan + UBSan, libFuzzer): CI makes it"),
        ("tools/fuzz 600", SKIP, "70 minutes of fuzzing; CI runs tools/fuzz 15"),
        ("ctest --test-dir build -L soak --output-on-failure", SKIP, "an hour: the soak test"),
        ("tests/soak/soak_test.py . build --seconds 3600 --interval 60 --out runs/soak", SKIP,
         "an hour: what the soak test runs"),
    ],
    "docs/rendering.md": [
        ("build/bin/robot3d view morphologies/caterpillar.urdf --duration 20 --out runs/caterpillar.html", RUN),
        ("build/bin/robot3d view morphologies/caterpillar.urdf --arena models/arenas/rough.arena --out runs/rough.html",
         RUN),
        ("build/bin/evorof view runs/pair1 --out runs/pair1/view.html", AS,
         "build/bin/evorof run experiments/coordinated_pair.toml --seed 1 --out runs/pair1 " + SHORT_PAIR
         + " >/dev/null && build/bin/evorof view runs/pair1 --out runs/pair1/view.html"),
        ("build/bin/evorof view runs/pair1 runs/pair2 --out runs/pairs.html", AS,
         "build/bin/evorof run experiments/coordinated_pair.toml --seed 2 --out runs/pair2 " + SHORT_PAIR
         + " >/dev/null && build/bin/evorof view runs/pair1 runs/pair2 --out runs/pairs.html"),
    ],
    "docs/robot3d.md": [
        ("cmake --install build --prefix /tmp/evorof", AS, "cmake --install build --prefix runs/evorof"),
    ],
}

FENCE = re.compile(r"^```(\S*)")
LOOKS_LIKE_A_COMMAND = re.compile(
    r"^\s*(\$ )?(build/bin/|build-fuzz/|tools/|cmake |ctest |EVOROF_BUILD=|CC=)")


def shell_commands(path):
    """[(line, command)] of the file's shell blocks; [(line, problem)] of unlabelled ones."""
    commands, problems = [], []
    lang, body, start = None, [], 0
    for number, line in enumerate(open(path).read().split("\n"), start=1):
        match = FENCE.match(line)
        if match and lang is None:
            lang, body, start = match.group(1), [], number
            continue
        if line.startswith("```") and lang is not None:
            if lang in ("sh", "bash", "shell", "console"):
                commands += block_commands(body, lang, start)
            elif lang == "" and any(LOOKS_LIKE_A_COMMAND.match(l) for _, l in body):
                problems.append((start, "a block of commands without a language: label it sh "
                                        "(or text for a synopsis)"))
            lang = None
            continue
        if lang is not None:
            body.append((number, line))
    return commands, problems


def block_commands(body, lang, start):
    out, current, first = [], "", None
    for number, line in body:
        if lang == "console":
            if line.startswith("$ "):
                out.append((number, line[2:].strip()))
            continue
        text = line.rstrip()
        if not current and (not text.strip() or text.strip().startswith("#")):
            continue
        first = first or number
        if text.endswith("\\"):
            current += text[:-1].strip() + " "
            continue
        current = re.sub(r"\s+#\s.*$", "", current + text.strip()).strip()
        out.append((first, re.sub(r"\s+", " ", current)))
        current, first = "", None
    return out


def scratch(source, build):
    """A scratch copy of the repository's inputs, build/ linked."""
    work = tempfile.mkdtemp(prefix="docs-commands-")
    for folder in ("experiments", "models", "morphologies", "tools", "tests/evorof/engine/defaults",
                   "tests/evorof/wrapper"):  # experiments/ holds the Python examples too
        shutil.copytree(os.path.join(source, folder), os.path.join(work, folder), symlinks=True)
    os.symlink(os.path.abspath(build), os.path.join(work, "build"))
    return work


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__.strip().splitlines()[-1].strip())
    source, build = sys.argv[1], sys.argv[2]
    listing = "--list" in sys.argv[3:]
    options = sys.argv[3:]
    # CMake's truth words: ON, 1, TRUE, YES
    mpi = "--mpi" in options[:-1] and options[options.index("--mpi") + 1].upper() in (
        "ON", "1", "TRUE", "YES")
    no_mpi = (None if mpi and shutil.which("mpirun") else
              "the build has no MPI (EVOROF_MPI OFF)" if not mpi else "no mpirun installed")
    failures = []
    files = ["README.md"] + sorted("docs/" + f for f in os.listdir(os.path.join(source, "docs"))
                                   if f.endswith(".md"))
    for name in files:
        found, problems = shell_commands(os.path.join(source, name))
        for line, problem in problems:
            failures.append("%s:%d: %s" % (name, line, problem))
        entries = {entry[0]: entry for entry in COMMANDS.get(name, [])}
        for command in set(entries) - {c for _, c in found}:
            failures.append("%s: COMMANDS lists '%s', which the file no longer has" % (name, command))
        for line, command in found:
            if command not in entries:
                failures.append("%s:%d: '%s' is neither run nor marked as not run (COMMANDS in %s)"
                                % (name, line, command, os.path.relpath(__file__, source)))
        if listing or failures:
            continue
    if failures or listing:
        for f in failures:
            print("FAILED: " + f)
        return 1 if failures else 0
    work = scratch(source, build)
    try:
        for name in files:
            found, _ = shell_commands(os.path.join(source, name))
            shutil.rmtree(os.path.join(work, "runs"), ignore_errors=True)
            os.makedirs(os.path.join(work, "runs"))
            entries = {entry[0]: entry for entry in COMMANDS.get(name, [])}
            for line, command in found:
                entry = entries[command]
                kind = entry[1]
                if kind == SKIP:
                    continue
                run, expected = command, 0
                if kind == MPI_RUN and no_mpi:
                    print("skipped  %s:%d: %s (%s)" % (name, line, command, no_mpi), flush=True)
                    continue
                if kind in (RUN, MPI_RUN) and len(entry) > 2:
                    run = command + " " + entry[2]
                elif kind == EXIT:
                    expected = entry[2]
                elif kind == AS:
                    run = entry[2]
                begin = time.monotonic()
                proc = subprocess.run(["bash", "-c", run], cwd=work, capture_output=True, text=True,
                                      timeout=300)
                seconds = time.monotonic() - begin
                print("%5.1f s  %s:%d: %s" % (seconds, name, line, run), flush=True)
                if proc.returncode != expected:
                    failures.append("%s:%d: '%s' exited %d, expected %d: %s" % (
                        name, line, run, proc.returncode, expected, proc.stderr.strip()[-400:]))
    finally:
        shutil.rmtree(work, ignore_errors=True)
    for f in failures:
        print("FAILED: " + f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
