"""What every plot tool (tools/plot_*) shares: its figure options, their checks, the default
title of a run directory, and the checked write of the figure.

  --dpi N       dots per inch of the written figure (20 to 1200; a PNG records it in its pHYs
                chunk); a PDF or SVG is drawn as vectors, N only sets its raster parts
  --title TEXT  the figure's title, instead of the one made from the run directory

The format is the output's extension: .png, .pdf or .svg (a name without one, /dev/stdout, is
a PNG). A bad value (a --dpi out of range or
not a whole number, another extension, a folder that does not exist or cannot be written, a
malformed or missing flag) is one line on stderr and exit code 2, before anything is drawn.

figure.savefig(path) leaves a failed last write unseen (`--out /dev/full` printed the path and
exited 0): the figure is drawn into memory first and written with one checked write, so a
full disk or a read-only place is an OSError naming the reason. PDF and SVG files carry no
date and SVG ids come from a fixed salt: the same input gives the same bytes.
"""
import argparse
import json
import os
import sys

import tomllib

import matplotlib

FORMATS = ("png", "pdf", "svg")
DPI_RANGE = (20, 1200)
# what savefig would otherwise stamp into the file (a creation date), per format
DATELESS = {"pdf": {"CreationDate": None}, "svg": {"Date": None}}


class FigureError(Exception):
    """A bad figure option or output: one line, exit code 2."""


class ArgumentParser(argparse.ArgumentParser):
    """argparse whose errors are one line on stderr and exit code 2 (no usage block)."""

    def error(self, message):
        sys.stderr.write("%s: %s\n" % (self.prog, message))
        sys.exit(2)


def add_figure_options(parser, default_dpi):
    """Adds --dpi N and --title TEXT to an argparse parser (read back with dpi_value)."""
    parser.add_argument("--dpi", default=str(default_dpi), metavar="N",
                        help="dots per inch, %d to %d (default %d)" % (DPI_RANGE + (default_dpi,)))
    parser.add_argument("--title", default=None, metavar="TEXT",
                        help="the figure's title (default: the run's experiment and seed)")


def dpi_value(text):
    """The dots per inch --dpi gives, or FigureError."""
    try:
        dpi = int(text)
    except (TypeError, ValueError):
        dpi = None
    if dpi is None or not DPI_RANGE[0] <= dpi <= DPI_RANGE[1]:
        raise FigureError("--dpi %s: expected a whole number from %d to %d" % ((text,) + DPI_RANGE))
    return dpi


def format_value(text, flag="--format"):
    """A format named by itself (plot_sweep's --format), or FigureError."""
    if text not in FORMATS:
        raise FigureError("%s %s: expected %s" % (flag, text, ", ".join(FORMATS)))
    return text


def figure_format(path):
    """The format a path names by its extension (lower case, without the dot); PNG without one."""
    return os.path.splitext(path)[1][1:].lower() or "png"


def check_output(path, flag="--out"):
    """The format of an output file from its extension; FigureError for another extension or a
    folder that does not exist or cannot be written (checked before anything is drawn)."""
    extension = figure_format(path)
    if extension not in FORMATS:
        raise FigureError("%s %s: expected a file ending in %s" %
                          (flag, path, ", ".join("." + f for f in FORMATS)))
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise FigureError("%s %s: cannot write into '%s': no such folder" % (flag, path, folder))
    if not os.access(folder, os.W_OK):
        raise FigureError("%s %s: cannot write into '%s': permission denied" % (flag, path, folder))
    return extension


def checked_options(args, path, flag="--out"):
    """The dots per inch of args.dpi once path is a figure file that can be written
    (check_output); FigureError otherwise."""
    check_output(path, flag)
    return dpi_value(args.dpi)


def save_figure(figure, path, dpi):
    """Writes figure to path at dpi, in the format of its extension (check_output first);
    FigureError `cannot write PATH: reason` when the file cannot be written whole."""
    import io

    image_format = figure_format(path)
    data = io.BytesIO()
    with matplotlib.rc_context({"svg.hashsalt": "evorof"}):
        figure.savefig(data, format=image_format, dpi=dpi, metadata=DATELESS.get(image_format))
    try:
        with open(path, "wb") as out:  # closing flushes: a write error is raised here at the latest
            out.write(data.getvalue())
    except OSError as e:
        raise FigureError("cannot write %s: %s" % (path, e.strerror or e))


def run_identity(run_dir):
    """(experiment, seed) of a run directory (docs/run-directory.md): the experiment as its
    config.toml describes it (environment type, morphology, controller type) and `[run] seed`
    (else summary.json's seed); (None, None) when the directory holds neither."""
    experiment, seed = None, None
    try:
        with open(os.path.join(run_dir, "config.toml"), "rb") as f:
            config = tomllib.load(f)
        environment = config.get("environment", {})
        experiment = str(environment.get("type", "")) or None
        morphology = environment.get("morphology")
        if experiment and isinstance(morphology, str) and morphology:
            experiment += " " + os.path.splitext(os.path.basename(morphology))[0]
        controller = config.get("controller", {}).get("type")
        if experiment and isinstance(controller, str) and controller:
            experiment += " (%s controller)" % controller
        seed = config.get("run", {}).get("seed")
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError, AttributeError):
        pass
    if seed is None:
        try:
            with open(os.path.join(run_dir, "summary.json")) as f:
                seed = json.load(f).get("seed")
        except (OSError, UnicodeDecodeError, ValueError, AttributeError):
            pass
    return experiment, seed if isinstance(seed, int) and not isinstance(seed, bool) else None


def run_title(run_dirs):
    """The default title of a figure of run directories: per experiment its seeds ("xor (ann
    controller), seeds 1, 2, 3"); a directory without config.toml is named by its folder (the
    real one: "." is the current folder's name)."""
    groups = []  # [(experiment, [seed])] in the order given
    for run_dir in run_dirs:
        experiment, seed = run_identity(run_dir)
        if experiment is None:
            experiment = os.path.basename(os.path.abspath(run_dir))
        for name, seeds in groups:
            if name == experiment:
                seeds.append(seed)
                break
        else:
            groups.append((experiment, [seed]))
    parts = []
    for name, seeds in groups:
        known = [s for s in seeds if s is not None]
        if not known:
            parts.append(name if len(seeds) == 1 else "%s, %d runs" % (name, len(seeds)))
        elif len(known) == 1 and len(seeds) == 1:
            parts.append("%s, seed %d" % (name, known[0]))
        else:
            shown = ", ".join(str(s) for s in known[:4])
            more = len(seeds) - min(4, len(known))
            parts.append("%s, seeds %s%s" % (name, shown, " and %d more" % more if more else ""))
    return "; ".join(parts)
