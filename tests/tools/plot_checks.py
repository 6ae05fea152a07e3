"""What the tests of the plot tools share: a tool loaded as a module, the checks collected and
reported, and the readers of the figure formats (PNG's pHYs chunk, an SVG's root)."""
import importlib.machinery
import importlib.util
import os
import struct
import sys
import xml.etree.ElementTree as ElementTree

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.realpath(__file__))))
TOOLS = os.path.join(ROOT, "tools")

failures = []


def check(condition, message):
    if not condition:
        failures.append(message)


def finish():
    """Prints the failed checks and exits 1 when there are any, else 0."""
    for f in failures:
        print("FAIL: " + f)
    sys.exit(1 if failures else 0)


def load_tool(name):
    """tools/NAME (a script without .py) as a module."""
    loader = importlib.machinery.SourceFileLoader(name, os.path.join(TOOLS, name))
    module = importlib.util.module_from_spec(importlib.util.spec_from_loader(name, loader))
    loader.exec_module(module)
    return module


def png_pixels_per_metre(data):
    """(x, y) pixels per metre of a PNG's pHYs chunk; None without one, a text when the data
    is no PNG or the chunk's unit is not the metre."""
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        return "no PNG signature"
    at = 8
    while at + 8 <= len(data):
        length, kind = struct.unpack(">I4s", data[at:at + 8])
        if kind == b"pHYs":
            x, y, unit = struct.unpack(">IIB", data[at + 8:at + 17])
            return (x, y) if unit == 1 else "pHYs unit %d" % unit
        at += 12 + length
    return None


def svg_root(data):
    """The root tag of an SVG document ("{http://www.w3.org/2000/svg}svg"), or why not XML."""
    try:
        return ElementTree.fromstring(data).tag
    except ElementTree.ParseError as e:
        return "not XML: %s" % e


SVG_ROOT = "{http://www.w3.org/2000/svg}svg"
