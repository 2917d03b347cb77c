#!/usr/bin/env python3
"""Writes a binary STL copy beside every Collada mesh (FILE.dae -> FILE.dae.stl) under the folders
given, for the simulator's visual geometry: MuJoCo 2.2 reads STL but not Collada, and the
published robots (example-robot-data's ANYmal and Kinova) ship their visual meshes as Collada.

    collada_to_stl.py FOLDER...

The conversion is Debian's assimp (assimp-utils). assimp turns a Z_UP Collada scene into its own
Y-up frame; the copy written here is rotated back, so its vertices are in the file's own axes, where
the URDF's <visual> origin places them. A copy newer than its source is kept. Exit status 1 if a
file could not be converted or a folder does not exist (each named on stderr); the others are
still written.
"""
import os
import re
import struct
import subprocess
import sys
import tempfile

RECORD = struct.Struct("<12fH")  # normal, three vertices, attribute byte count


def up_axis(path):
    with open(path, "r", errors="replace") as f:
        head = f.read(1 << 16)
    m = re.search(r"<up_axis>\s*([XYZ])_UP\s*</up_axis>", head)
    return m.group(1) if m else "Y"  # COLLADA's default


def triangles(stl_text):
    """The triangles of an ASCII STL as lists of 9 floats; facets that are not triangles (assimp
    writes a Collada line primitive as a facet of 2 vertices) are dropped."""
    out, loop = [], None
    for line in stl_text.splitlines():
        word = line.split()
        if not word:
            continue
        if word[0] == "outer":
            loop = []
        elif word[0] == "vertex" and loop is not None:
            loop.extend(float(v) for v in word[1:4])
        elif word[0] == "endloop":
            if loop is not None and len(loop) == 9:
                out.append(loop)
            loop = None
    return out


def convert(src, dst):
    axis = up_axis(src)
    if axis == "X":
        raise RuntimeError("X_UP scenes are not handled")
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "mesh.stl")
        run = subprocess.run(["assimp", "export", src, out, "-fstl"], capture_output=True, text=True)
        if run.returncode != 0 or not os.path.isfile(out):
            said = (run.stderr or run.stdout).strip().splitlines()
            raise RuntimeError("assimp export failed" + (": " + said[-1] if said else ""))
        with open(out, "r", errors="replace") as f:
            tris = triangles(f.read())
    if not tris:
        raise RuntimeError("no triangles in the scene")
    body = bytearray()
    for t in tris:
        if axis == "Z":
            # assimp's frame is the scene rotated by -90 deg about x: (x, y, z) -> (x, z, -y); undo it.
            for k in range(0, 9, 3):
                t[k + 1], t[k + 2] = -t[k + 2], t[k + 1]
        # Normal from the winding (MuJoCo recomputes normals; STL readers expect one).
        ax, ay, az = t[3] - t[0], t[4] - t[1], t[5] - t[2]
        bx, by, bz = t[6] - t[0], t[7] - t[1], t[8] - t[2]
        n = (ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx)
        norm = (n[0] ** 2 + n[1] ** 2 + n[2] ** 2) ** 0.5 or 1.0
        body += RECORD.pack(n[0] / norm, n[1] / norm, n[2] / norm, *t, 0)
    header = b"splitmpc: " + os.path.basename(src).encode()
    tmp_dst = dst + ".tmp"
    with open(tmp_dst, "wb") as f:
        f.write(header[:80].ljust(80, b"\0"))
        f.write(struct.pack("<I", len(tris)))
        f.write(body)
    os.replace(tmp_dst, dst)


def main(folders):
    if not folders:
        print("usage: collada_to_stl.py FOLDER...", file=sys.stderr)
        return 2
    failed = written = 0
    for folder in folders:
        if not os.path.isdir(folder):
            print("collada_to_stl: %s: no such folder" % folder, file=sys.stderr)
            failed += 1
            continue
        for dirpath, _, files in os.walk(folder):
            for name in sorted(files):
                if not name.lower().endswith(".dae"):
                    continue
                src = os.path.join(dirpath, name)
                dst = src + ".stl"
                if os.path.isfile(dst) and os.path.getmtime(dst) >= os.path.getmtime(src):
                    continue
                try:
                    convert(src, dst)
                    written += 1
                except (RuntimeError, OSError, ValueError) as e:  # ValueError: UnicodeDecodeError, a bad number
                    print("collada_to_stl: %s: %s" % (src, e), file=sys.stderr)
                    failed += 1
    if written:
        print("collada_to_stl: wrote %d STL copies of Collada meshes" % written)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
