"""The viewer in a browser: Debian's chromium, headless, opens a page written by `cagebench view`
from file://, logs no console message (no error, no warning), and its screenshot with the
image's camera (?camera=render) shows the object, the gripper and the caging loop where the
off-screen render of the same scene (view --png) shows them, compared on coarse masks.

Run by CTest (viewer_browser) with CAGEBENCH_EXE and CAGEBENCH_SOURCE_DIR set."""

import json
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import zlib

EXE = os.environ["CAGEBENCH_EXE"]
SOURCE = os.environ["CAGEBENCH_SOURCE_DIR"]
CELL = 16  # pixels per side of a mask cell


def read_png(path):
    """(width, height, rows of (r, g, b) tuples) of an 8-bit RGB or RGBA PNG."""
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", path
    pos, idat, width = 8, b"", 0
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour = struct.unpack(">IIBB", body[:10])
            assert depth == 8 and colour in (2, 6), (path, depth, colour)
            channels = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw = zlib.decompress(idat)
    stride = width * channels
    rows, previous = [], bytearray(stride)
    for y in range(height):
        start = y * (stride + 1)
        kind, line = raw[start], bytearray(raw[start + 1:start + 1 + stride])
        for i in range(stride):
            left = line[i - channels] if i >= channels else 0
            up = previous[i]
            corner = previous[i - channels] if i >= channels else 0
            if kind == 1:
                line[i] = (line[i] + left) & 255
            elif kind == 2:
                line[i] = (line[i] + up) & 255
            elif kind == 3:
                line[i] = (line[i] + (left + up) // 2) & 255
            elif kind == 4:
                p = left + up - corner
                pa, pb, pc = abs(p - left), abs(p - up), abs(p - corner)
                line[i] = (line[i] + (left if pa <= pb and pa <= pc else up if pb <= pc else corner)) & 255
        rows.append([tuple(line[x * channels:x * channels + 3]) for x in range(width)])
        previous = line
    return width, height, rows


def is_object(p):  # the object's orange, however lit
    r, g, b = p
    return r - b > 30 and r > 150


def is_gripper(p):  # the links' steel grey (blue above red)
    r, g, b = p
    return b - r > 8 and r < 225 and b - g < 30


def is_loop(p):  # the caging loop's violet
    r, g, b = p
    return b - g > 60 and r - g > 20


def mask(rows, width, height, test):
    cells = set()
    for y in range(0, height, 2):
        for x in range(0, width, 2):
            if test(rows[y][x]):
                cells.add((x // CELL, y // CELL))
    return cells


def main():
    chromium = shutil.which("chromium")
    if not chromium:
        sys.exit("viewer_browser: chromium not found (Debian package chromium; bash "
                 "scripts/setup.sh installs it)")
    tmp = tempfile.mkdtemp(prefix="cagebench-browser-")
    scene = os.path.join(SOURCE, "scenes", "dumbbell.json")
    synth = subprocess.run([EXE, "synth", scene, "--json"], capture_output=True, text=True,
                           check=True).stdout
    open(os.path.join(tmp, "synth.json"), "w").write(synth)
    page, ref = os.path.join(tmp, "page.html"), os.path.join(tmp, "ref.png")
    out = subprocess.run([EXE, "view", os.path.join(tmp, "synth.json"), "--object", scene,
                          "--out", page, "--png", ref, "--json"], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    drawn = json.loads(out.stdout)["scenes"][0]
    # The packaged PR2 is drawn with its link meshes (its URDF's visual geometry).
    assert drawn["loops"] == 1 and drawn["meshes"] > 0 and drawn["object_faces"] > 0, drawn
    shot = os.path.join(tmp, "shot.png")
    width, height, rows = read_png(ref)
    run = subprocess.run(
        [chromium, "--headless", "--no-sandbox", "--use-angle=swiftshader",
         "--enable-unsafe-swiftshader", "--hide-scrollbars", "--no-first-run",
         "--disable-extensions", "--enable-logging=stderr", "--v=0",
         f"--window-size={width},{height}", f"--screenshot={shot}",
         "file://" + page + "?camera=render"],
        capture_output=True, text=True, timeout=120)
    console = [line for line in run.stderr.splitlines() if ":CONSOLE" in line]
    assert not console, "console messages:\n" + "\n".join(console)
    assert os.path.isfile(shot), run.stderr[-2000:]
    w2, h2, rows2 = read_png(shot)
    assert (w2, h2) == (width, height), ((w2, h2), (width, height))
    for name, test, least in (("object", is_object, 0.85), ("gripper", is_gripper, 0.75),
                              ("loop", is_loop, 0.6)):
        expected, seen = mask(rows, width, height, test), mask(rows2, w2, h2, test)
        assert expected, f"{name}: not in the off-screen render"
        near = {(x + dx, y + dy) for x, y in seen for dx in (-1, 0, 1) for dy in (-1, 0, 1)}
        found = len(expected & near) / len(expected)
        extra = len(seen - {(x + dx, y + dy) for x, y in expected
                            for dx in (-1, 0, 1) for dy in (-1, 0, 1)}) / max(len(seen), 1)
        print(f"{name}: {len(expected)} cells in the render, {100 * found:.0f}% of them in the "
              f"page, {100 * extra:.0f}% of the page's elsewhere")
        assert found >= least, f"{name}: only {100 * found:.0f}% where the render shows it"
        assert extra <= 0.15, f"{name}: {100 * extra:.0f}% of the page's cells elsewhere"
    shutil.rmtree(tmp)


if __name__ == "__main__":
    main()
