#!/usr/bin/env bash
# Test (label simulator) of scripts/lib/collada_to_stl.py, which scripts/install-deps runs on the
# published robots' Collada meshes: a Z_UP and a Y_UP scene with the same triangle (vertices
# (1,0,0), (0,2,0), (0,0,3) in the file's axes) and a line primitive each give a binary STL of that
# one triangle in the file's axes (assimp itself turns a Z_UP scene to its Y-up frame); a copy
# newer than its source is kept; an unreadable file, or a folder that does not exist, fails with
# its name and exit status 1.
#   collada_to_stl.sh SOURCE_DIR
set -euo pipefail
src=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "FAILED: $*"; exit 1; }
scene() {
  cat <<DAE
<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="meter" meter="1"/><up_axis>$1</up_axis></asset>
  <library_geometries>
    <geometry id="g" name="g">
      <mesh>
        <source id="p">
          <float_array id="pa" count="12">0 0 0  1 0 0  0 2 0  0 0 3</float_array>
          <technique_common><accessor source="#pa" count="4" stride="3"><param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/></accessor></technique_common>
        </source>
        <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
        <triangles count="1"><input semantic="VERTEX" source="#v" offset="0"/><p>1 2 3</p></triangles>
        <lines count="1"><input semantic="VERTEX" source="#v" offset="0"/><p>0 1</p></lines>
      </mesh>
    </geometry>
  </library_geometries>
  <library_visual_scenes><visual_scene id="s"><node id="n"><instance_geometry url="#g"/></node></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
DAE
}
mkdir -p "$dir/a/b"
scene Z_UP > "$dir/a/z.dae"
scene Y_UP > "$dir/a/b/y.DAE"
out=$(python3 "$src/scripts/lib/collada_to_stl.py" "$dir/a") || fail "conversion failed: $out"
echo "$out"
python3 - "$dir/a/z.dae.stl" "$dir/a/b/y.DAE.stl" <<'PY' || fail "the STL copies do not hold the triangle in the file's axes"
import struct, sys
for path in sys.argv[1:]:
    data = open(path, "rb").read()
    (n,) = struct.unpack_from("<I", data, 80)
    assert len(data) == 84 + 50 * n, (path, len(data), n)
    assert n == 1, (path, "triangles", n)  # the line primitive is dropped
    r = struct.unpack_from("<12f", data, 84)
    v = [round(x, 6) + 0.0 for x in r[3:]]
    assert v == [1, 0, 0, 0, 2, 0, 0, 0, 3], (path, v)
    nrm = [round(x, 6) + 0.0 for x in r[:3]]
    assert nrm == [round(x / 7, 6) for x in (6, 3, 2)], (path, nrm)  # unit normal of the winding
    print("collada_to_stl.sh:", path.split("/")[-1], "holds", v)
PY
# Kept when newer than its source: nothing is written the second time.
again=$(python3 "$src/scripts/lib/collada_to_stl.py" "$dir/a") || fail "second run failed"
[ -z "$again" ] || fail "second run wrote again: $again"
# An unreadable scene: named, exit status 1, the others untouched.
echo "not a collada file" > "$dir/a/bad.dae"
set +e
err=$(python3 "$src/scripts/lib/collada_to_stl.py" "$dir/a" 2>&1); rc=$?
set -e
[ $rc = 1 ] || fail "exit status $rc for an unreadable scene (expected 1): $err"
case "$err" in *"bad.dae: "*) ;; *) fail "the error does not name bad.dae: $err" ;; esac
[ ! -e "$dir/a/bad.dae.stl" ] || fail "an STL was written for the unreadable scene"
# A folder that does not exist: named, exit status 1.
set +e
err2=$(python3 "$src/scripts/lib/collada_to_stl.py" "$dir/no_such_folder" 2>&1); rc=$?
set -e
[ $rc = 1 ] || fail "exit status $rc for a missing folder (expected 1): $err2"
case "$err2" in *"no_such_folder: no such folder"*) ;; *) fail "the error does not name the missing folder: $err2" ;; esac
echo "collada_to_stl.sh: passed ($err; $err2)"
