#!/usr/bin/python3
"""tools/plot_fitness: the dotted line of one run is the population mean of generations.csv
(not the mean of the generation's evaluations in fitness.csv), every line is labelled for
what it is, and several runs plot the median of those population means."""
import os
import subprocess
import sys
import tempfile

from plot_checks import TOOLS, check, finish, load_tool

TOOL = os.path.join(TOOLS, "plot_fitness")
plot_fitness = load_tool("plot_fitness")
import matplotlib.pyplot as plt  # noqa: E402  (the tool chose the Agg backend)


def write_run(directory, population_means):
    """Two islands, three generations; the evaluations' means differ from the populations'."""
    os.makedirs(directory)
    with open(os.path.join(directory, "fitness.csv"), "w") as f:
        f.write("evaluation,generation,island,individual,parents,fitness,genome_size\n")
        n = 0
        for g in range(3):
            for island in range(2):
                for fitness in (0.0, 1.0 + g):  # mean of the evaluations: (1 + g) / 2
                    n += 1
                    f.write("%d,%d,%d,%d,,%g,3\n" % (n, g, island, n, fitness))
    with open(os.path.join(directory, "generations.csv"), "w") as f:
        f.write("generation,evaluations,island,mean,best,best_ever\n")
        for g in range(3):
            for island in range(2):
                f.write("%d,%d,%d,%g,%g,%g\n" % (g, 4 * (g + 1), island,
                                                  population_means[island][g], 1 + g, 1 + g))


with tempfile.TemporaryDirectory() as tmp:
    means = {0: [0.9, 1.8, 2.7], 1: [0.8, 1.6, 2.4]}
    run = os.path.join(tmp, "a")
    write_run(run, means)
    islands = plot_fitness.read(os.path.join(run, "fitness.csv"))
    population = plot_fitness.read_population_means(os.path.join(run, "generations.csv"))
    fig, ax = plt.subplots()
    plot_fitness.plot_one(ax, islands, "module", False, None, population)
    lines = {line.get_label(): line for line in ax.get_lines()}
    check(set(lines) == {"module 0: population mean", "module 0: best so far",
                         "module 1: population mean", "module 1: best so far"},
          "labels of one run: %s" % sorted(lines))
    for island in (0, 1):
        mean = lines.get("module %d: population mean" % island)
        check(mean is not None and list(mean.get_ydata()) == means[island],
              "module %d: the dotted line is not generations.csv's mean: %s" %
              (island, None if mean is None else list(mean.get_ydata())))
        best = lines.get("module %d: best so far" % island)
        check(best is not None and list(best.get_ydata()) == [1.0, 2.0, 3.0],
              "module %d: best so far %s" % (island, None if best is None else
                                             list(best.get_ydata())))
    fig, ax = plt.subplots()
    plot_fitness.plot_one(ax, islands, "island", True, None, population)
    check("island 0: best of the generation's evaluations" in [l.get_label() for l in ax.get_lines()],
          "--generation-best is not labelled as the generation's best")

    # several runs: the median over the runs of the islands' mean population mean
    other = os.path.join(tmp, "b")
    write_run(other, {0: [0.1, 0.2, 0.3], 1: [0.3, 0.4, 0.5]})
    fig, ax = plt.subplots()
    plot_fitness.plot_seeds(ax, [islands, plot_fitness.read(os.path.join(other, "fitness.csv"))],
                            False, [population, plot_fitness.read_population_means(
                                os.path.join(other, "generations.csv"))])
    lines = {line.get_label(): line for line in ax.get_lines()}
    mean = lines.get("population mean: median of 2 runs")
    expected = [(0.85 + 0.2) / 2, (1.7 + 0.3) / 2, (2.55 + 0.4) / 2]
    check(mean is not None and all(abs(y - e) < 1e-12 for y, e in zip(mean.get_ydata(), expected)),
          "several runs: population mean %s, expected %s" %
          (None if mean is None else list(mean.get_ydata()), expected))
    check("best so far: median of 2 runs" in lines, "several runs: labels %s" % sorted(lines))

    # the command writes a PNG; a run without generations.csv is exit 2 naming it
    out = os.path.join(tmp, "a.png")
    done = subprocess.run([sys.executable, TOOL, run, "--out", out], capture_output=True, text=True)
    check(done.returncode == 0 and open(out, "rb").read(8) == b"\x89PNG\r\n\x1a\n",
          "plot_fitness RUN failed: %s" % done.stderr)
    os.remove(os.path.join(other, "generations.csv"))
    done = subprocess.run([sys.executable, TOOL, other], capture_output=True, text=True)
    check(done.returncode == 2 and "generations.csv" in done.stderr,
          "a run without generations.csv: exit %d, %s" % (done.returncode, done.stderr))

finish()
