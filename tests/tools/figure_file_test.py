#!/usr/bin/python3
"""tools/figure_file.py and the plot tools using it: --dpi N and --title TEXT, the format by the
output's extension (PNG with its signature and the dpi in its pHYs chunk, PDF starting with
%PDF, SVG an XML document with an <svg> root), the same bytes for the same input, and default
titles from the run directory's config.toml (experiment and seed), never its name as given."""
import os
import subprocess
import sys
import tempfile

from plot_checks import TOOLS, SVG_ROOT, check, failures, finish, png_pixels_per_metre, svg_root
sys.path.insert(0, TOOLS)
import figure_file  # noqa: E402


def run(command, cwd):
    done = subprocess.run(command, cwd=cwd, capture_output=True)
    check(done.returncode == 0, "%s: exit %d: %s" % (" ".join(command), done.returncode,
                                                   done.stderr.decode(errors="replace")))
    return done


CONFIG = """# resolved configuration: every key with the value used
[controller]
type = 'cpg'

[environment]
morphology = 'morphologies/caterpillar.urdf'
type = 'organism'

[run]
seed = 7
"""

with tempfile.TemporaryDirectory() as tmp:
    run_dir = os.path.join(tmp, "cat7")
    os.makedirs(os.path.join(run_dir, "best"))
    with open(os.path.join(run_dir, "config.toml"), "w") as f:
        f.write(CONFIG)
    with open(os.path.join(run_dir, "fitness.csv"), "w") as f:
        f.write("evaluation,generation,island,individual,parents,fitness,genome_size\n"
                "1,0,0,0,,1.5,3\n2,0,0,1,,2.5,3\n3,1,0,2,,2.75,3\n")
    with open(os.path.join(run_dir, "generations.csv"), "w") as f:
        f.write("generation,evaluations,island,mean,best,best_ever\n0,2,0,2,2.5,2.5\n"
                "1,3,0,2.6,2.75,2.75\n")
    with open(os.path.join(run_dir, "hinges.csv"), "w") as f:
        f.write("t,m0_hinge.angle,m1_hinge.angle\n0,0.1,0.2\n0.1,0.2,0.1\n0.2,0.3,0.0\n")
    with open(os.path.join(run_dir, "best", "trajectory.csv"), "w") as f:
        f.write("t,com.x,com.y,com.z\n0,0,0,0.05\n0.1,0.1,0.05,0.05\n0.2,0.2,0.1,0.05\n")
    expected_title = "organism caterpillar (cpg controller), seed 7"
    tools = {
        "plot_fitness": lambda out: [os.path.join(TOOLS, "plot_fitness"), ".", "--out", out],
        "plot_hinges": lambda out: [os.path.join(TOOLS, "plot_hinges"), ".", "--out", out],
        "plot_trajectory": lambda out: [os.path.join(TOOLS, "plot_trajectory"),
                                        "best/trajectory.csv", "--out", out],
    }
    for tool, command in tools.items():
        for dpi in (72, 300):
            out = os.path.join(tmp, "%s-%d.png" % (tool, dpi))
            run(command(out) + ["--dpi", str(dpi)], run_dir)
            with open(out, "rb") as f:
                found = png_pixels_per_metre(f.read())
            # pHYs holds whole pixels per metre: dpi / 0.0254 rounded (72: 2835, 300: 11811)
            expected = {72: 2835, 300: 11811}[dpi]
            check(found == (expected, expected),
                  "%s --dpi %d: the PNG's pHYs gives %s, not %d" % (tool, dpi, found, expected))
        pdf = os.path.join(tmp, tool + ".pdf")
        run(command(pdf), run_dir)
        with open(pdf, "rb") as f:
            first = f.read()
        check(first.startswith(b"%PDF-"), "%s: the .pdf does not start with %%PDF" % tool)
        run(command(pdf), run_dir)
        with open(pdf, "rb") as f:
            check(f.read() == first, "%s: two PDFs of the same input differ" % tool)
        svg = os.path.join(tmp, tool + ".svg")
        run(command(svg), run_dir)
        with open(svg, "rb") as f:
            data = f.read()
        root = svg_root(data)
        check(root == SVG_ROOT, "%s: the .svg's root is %s" % (tool, root))
        run(command(svg), run_dir)
        with open(svg, "rb") as f:
            check(f.read() == data, "%s: two SVGs of the same input differ" % tool)
        # matplotlib's SVG writes each text as a comment beside its glyphs
        text = data.decode()
        check("<!-- %s" % expected_title in text,
              "%s: the default title is not '%s' (the run given as '.')" % (tool, expected_title))
        run(command(svg) + ["--title", "Fig. 8 of the paper"], run_dir)
        with open(svg) as f:
            text = f.read()
        check("<!-- Fig. 8 of the paper -->" in text and expected_title not in text,
              "%s: --title is not the figure's title" % tool)

    # titles: summary.json's seed without config.toml's, the folder's own name without either,
    # several seeds of one experiment listed once
    check(figure_file.run_title([run_dir]) == expected_title, "run_title of one run")
    bare = os.path.join(tmp, "bare")
    os.makedirs(bare)
    check(figure_file.run_title([bare]) == "bare", "a folder without config.toml: its name")
    here = os.getcwd()
    os.chdir(bare)
    check(figure_file.run_title(["."]) == "bare", "'.' is titled %r" % figure_file.run_title(["."]))
    os.chdir(here)
    other = os.path.join(tmp, "cat9")
    os.makedirs(other)
    with open(os.path.join(other, "config.toml"), "w") as f:
        f.write(CONFIG.replace("seed = 7", ""))
    with open(os.path.join(other, "summary.json"), "w") as f:
        f.write('{"seed": 9, "evaluations": 3}\n')
    check(figure_file.run_identity(other) == ("organism caterpillar (cpg controller)", 9),
          "summary.json's seed: %s" % (figure_file.run_identity(other),))
    title = figure_file.run_title([run_dir, other, bare])
    check(title == "organism caterpillar (cpg controller), seeds 7, 9; bare", "several: " + title)

    # the option checks, one message each
    for text in ("19", "1201", "abc", "72.5", ""):
        try:
            figure_file.dpi_value(text)
            failures.append("--dpi %r accepted" % text)
        except figure_file.FigureError as e:
            check(str(e).startswith("--dpi %s: " % text), "--dpi %r: %s" % (text, e))
    check(figure_file.dpi_value("20") == 20 and figure_file.dpi_value("1200") == 1200,
          "--dpi 20 and 1200 are in range")
    for path, reason in ((os.path.join(tmp, "x.jpg"), "expected a file ending in"),
                         (os.path.join(tmp, "none", "x.png"), "no such folder")):
        try:
            figure_file.check_output(path)
            failures.append("--out %s accepted" % path)
        except figure_file.FigureError as e:
            check(reason in str(e), "--out %s: %s" % (path, e))
    check(figure_file.check_output(os.path.join(tmp, "x.SVG")) == "svg", "an upper-case extension")

finish()
