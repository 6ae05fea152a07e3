#!/usr/bin/python3
"""tools/plot_sweep: the smallest p the sweep's groups can reach against the exact
combinatorial value (every rank order of two groups enumerated), the warning when no test can
be significant (printed and under the box plots), every run a point over its box, descriptor
panels only for the descriptors that vary across the runs, the plots in each format (PNG with
the dpi in its pHYs chunk, PDF, SVG) and bad options one line with exit code 2."""
import itertools
import math
import os
import subprocess
import tempfile

from plot_checks import (TOOLS, SVG_ROOT, check, failures, finish, load_tool,
                         png_pixels_per_metre, svg_root)

TOOL = os.path.join(TOOLS, "plot_sweep")
plot_sweep = load_tool("plot_sweep")


def exact_two_sided_p(a, b):
    """Two-sided exact Mann-Whitney p of ranks a against ranks b (no ties), by enumerating
    every way to choose len(a) of the len(a) + len(b) ranks: twice the share of the orders
    whose U is at least as far from n m / 2 on the observed side, capped at 1."""
    n, m = len(a), len(b)
    ranks = list(range(n + m))

    def u(first):
        second = [r for r in ranks if r not in first]
        return sum(1 for x in first for y in second if x > y)
    observed = u(a)
    upper = max(observed, n * m - observed)
    orders = list(itertools.combinations(ranks, n))
    tail = sum(1 for c in orders if u(c) >= upper)
    return min(1.0, 2.0 * tail / len(orders))


# the smallest p over every arrangement of the ranks, against 2 / C(n + m, n)
for n, m in [(1, 1), (2, 2), (2, 3), (3, 3), (3, 4), (4, 4), (2, 6), (5, 3)]:
    ranks = list(range(n + m))
    smallest = min(exact_two_sided_p(list(c), [r for r in ranks if r not in c])
                   for c in itertools.combinations(ranks, n))
    got = plot_sweep.smallest_p(n, m)
    check(abs(got - smallest) < 1e-15, "smallest p of %d and %d runs: %r, enumerated %r" %
          (n, m, got, smallest))
    check(got == min(1.0, 2.0 / math.comb(n + m, n)), "%d and %d: not 2/C(n+m,n)" % (n, m))
check(plot_sweep.smallest_p(3, 3) == 0.1, "3 against 3 runs: %r" % plot_sweep.smallest_p(3, 3))
# beyond the exact limit: the normal approximation at U = n m (tiny, but a number)
check(0 < plot_sweep.smallest_p(31, 30) < 1e-10, "31 and 30 runs: %r" % plot_sweep.smallest_p(31, 30))


def row(morphology, treatment, seed, speed, modules=5, mass=1.2):
    return {"morphology": morphology, "treatment": treatment, "seed": str(seed),
            "modules": str(modules), "mass_kg": str(mass), "best_fitness": str(speed),
            "best_speed_m_per_s": str(speed), "best_displacement_m": str(speed * 10),
            "evaluations": "40"}


three = [row(m, "base", s, 0.1 * s + (0.5 if m == "b" else 0)) for m in ("a", "b")
         for s in (1, 2, 3)]
found = plot_sweep.reachable(three, ["a", "b"], ["base"])
check(found is not None and found[:4] == (0.1, 0.1, 3, 3), "3 against 3: %s" % (found,))
warning = plot_sweep.power_warning(three, ["a", "b"], ["base"])
check(warning is not None and "smallest two-sided Mann-Whitney p is 0.1 (2/C(6,3))" in warning,
      "no warning for 3 against 3: %s" % warning)
four = [row(m, "base", s, 0.1 * s) for m in ("a", "b") for s in (1, 2, 3, 4)]
check(plot_sweep.power_warning(four, ["a", "b"], ["base"]) is None,
      "4 against 4 runs reach 2/70 < 0.05: no warning wanted")
# three morphologies of 4 runs: 2/70 each, Holm over 3 pairs 6/70 = 0.0857: never significant
four3 = [row(m, "base", s, 0.1 * s) for m in ("a", "b", "c") for s in (1, 2, 3, 4)]
warning = plot_sweep.power_warning(four3, ["a", "b", "c"], ["base"])
check(warning is not None and "Holm-corrected over 3 pairs 0.0857" in warning,
      "three groups of 4: %s" % warning)
check(plot_sweep.power_warning(three[:3], ["a"], ["base"]) is None, "one group: no comparison")

# descriptors: modules varies, mass_kg is the same in every run, an empty one is no number
mixed = [row("a", "base", 1, 0.1, 5), row("b", "base", 1, 0.2, 8)]
mixed[0]["bbox"] = ""
mixed[1]["bbox"] = "0.3"
check(plot_sweep.varying_descriptors(mixed, ["modules", "mass_kg", "bbox"]) == ["modules"],
      "varying: %s" % plot_sweep.varying_descriptors(mixed, ["modules", "mass_kg", "bbox"]))

# every run a point over its box
fig = plot_sweep.plot_speed(three, ["a", "b"], ["base"], "best_speed_m_per_s", "speed", "t", None)
ax = fig.axes[0]
points = [line for line in ax.get_lines() if line.get_marker() == "o" and len(line.get_xdata())]
ys = sorted(y for line in points for y in line.get_ydata())
check(ys == sorted(float(r["best_speed_m_per_s"]) for r in three),
      "the points over the boxes: %s" % ys)
check(all(abs(x - round(x)) <= 0.4 for line in points for x in line.get_xdata()),
      "a point is off its box")


def write_sweep(directory, rows, descriptors):
    os.makedirs(directory)
    columns = ["morphology", "treatment", "seed"] + descriptors + plot_sweep.RESULT_COLUMNS
    with open(os.path.join(directory, "results.csv"), "w") as f:
        f.write(",".join(columns) + "\n")
        for r in rows:
            f.write(",".join(r.get(c, "") for c in columns) + "\n")
    with open(os.path.join(directory, "sweep.json"), "w") as f:
        f.write('{"format": "evorof-sweep 1", "experiment": "experiments/caterpillar_cpg.toml", '
                '"runs": []}\n')
    for r in rows:
        run = os.path.join(directory, "runs", r["morphology"], r["treatment"], "seed-" + r["seed"])
        os.makedirs(run)
        with open(os.path.join(run, "generations.csv"), "w") as f:
            f.write("generation,evaluations,island,mean,best,best_ever\n0,10,0,0.1,0.2,0.2\n"
                    "1,20,0,0.2,%s,%s\n" % (r["best_fitness"], r["best_fitness"]))


def tool(*args):
    return subprocess.run([TOOL] + list(args), capture_output=True, text=True)


with tempfile.TemporaryDirectory() as tmp:
    sweep = os.path.join(tmp, "sweep")
    rows = [row(m, "base", s, 0.1 * s + (0.5 if m == "b" else 0), 5 if m == "a" else 8)
            for m in ("a", "b") for s in (1, 2, 3)]
    write_sweep(sweep, rows, ["modules", "mass_kg"])
    for extension in ("png", "pdf", "svg"):
        done = tool(sweep, "--format", extension, "--dpi", "150")
        check(done.returncode == 0, "--format %s: exit %d: %s" % (extension, done.returncode,
                                                                 done.stderr))
        check(done.stderr.count("\n") == 1 and
              "plot_sweep: warning: groups too small for any test to reach p < 0.05" in done.stderr
              and "p is 0.1 (2/C(6,3))" in done.stderr, "the warning on stderr: %r" % done.stderr)
        for stem in ("speed", "fitness", "descriptors"):
            path = os.path.join(sweep, "plots", "%s.%s" % (stem, extension))
            if not os.path.isfile(path):
                failures.append("%s not written" % path)
                continue
            with open(path, "rb") as f:
                data = f.read()
            if extension == "png":
                # pHYs holds whole pixels per metre: 150 / 0.0254 rounded
                found = png_pixels_per_metre(data)
                check(found == (5906, 5906), "%s: pHYs %s pixels per metre, not 5906" % (path, found))
            elif extension == "pdf":
                check(data.startswith(b"%PDF-"), "%s does not start with %%PDF" % path)
            else:
                root = svg_root(data)
                check(root == SVG_ROOT, "%s: root %s" % (path, root))
    with open(os.path.join(sweep, "plots", "descriptors.svg")) as f:
        text = f.read()
    # matplotlib's SVG writes each text as a comment: the varying descriptor's axis, no other
    check("<!-- modules -->" in text and "mass_kg" not in text,
          "descriptors.svg: a panel for a constant descriptor, or none for modules")
    with open(os.path.join(sweep, "plots", "speed.svg")) as f:
        text = f.read()
    check("<!-- caterpillar_cpg: best speed (m/s) over 3 seeds -->" in text,
          "speed.svg: the default title is not sweep.json's experiment")
    check("warning: groups too small" in text, "speed.svg: no warning under the box plots")
    done = tool(sweep, "--format", "svg", "--title", "Which walks fastest?")
    with open(os.path.join(sweep, "plots", "fitness.svg")) as f:
        check("<!-- Which walks fastest? -->" in f.read(), "--title is not the plots' title")

    # no descriptor varies: no panel, and an older one is not left to be shown
    same = os.path.join(tmp, "same")
    write_sweep(same, [row(m, "base", s, 0.1 * s) for m in ("a", "b") for s in (1, 2, 3, 4, 5)],
                ["modules", "mass_kg"])
    os.makedirs(os.path.join(same, "plots"))
    open(os.path.join(same, "plots", "descriptors.png"), "w").close()
    done = tool(same)
    check(done.returncode == 0 and done.stderr == "", "5 against 5: exit %d, stderr %r" %
          (done.returncode, done.stderr))
    check(os.path.isfile(os.path.join(same, "plots", "speed.png")) and
          not os.path.exists(os.path.join(same, "plots", "descriptors.png")),
          "descriptors.png drawn (or left) though no descriptor varies")

    # bad options: one line, exit code 2, nothing written
    for args, message in ((["--format", "jpg"], "--format jpg: expected png, pdf, svg"),
                          (["--dpi", "0"], "--dpi 0: expected a whole number from 20 to 1200"),
                          (["--dpi", "x"], "--dpi x: expected"),
                          (["--dpi"], "argument --dpi: expected one argument"),
                          (["--nope"], "unrecognized arguments: --nope")):
        done = tool(os.path.join(tmp, "same"), *args)
        check(done.returncode == 2 and done.stderr.count("\n") == 1 and message in done.stderr,
              "%s: exit %d, %r" % (args, done.returncode, done.stderr))

finish()
