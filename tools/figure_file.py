"""Saving a matplotlib figure as a checked write, shared by the plot tools (tools/plot_*).

figure.savefig(path) leaves a failed last write unseen (`--out /dev/full` printed the path and
exited 0): the figure is drawn into memory first and written with one checked write, so a
full disk or a read-only place is an OSError naming the reason.
"""
import io
import os

import matplotlib


def save_figure(figure, path, **options):
    """Writes figure to path (format from its extension, else matplotlib's default);
    raises OSError when the file cannot be written whole."""
    extension = os.path.splitext(path)[1][1:].lower()
    image_format = extension or matplotlib.rcParams["savefig.format"]
    data = io.BytesIO()
    figure.savefig(data, format=image_format, **options)
    with open(path, "wb") as out:  # closing flushes: a write error is raised here at the latest
        out.write(data.getvalue())
