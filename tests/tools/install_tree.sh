#!/usr/bin/env bash
# An installed Ratchet that owes nothing to its source tree: the sources are
# copied to WORK, built without tests and benchmarks (GoogleTest and Google
# Benchmark hidden from CMake, so neither can be needed), installed into a
# prefix; then the copy of the sources and its build are deleted, the prefix is
# moved, and `ratchet run two_disks` runs from an unrelated directory.
#   usage: install_tree.sh SOURCE_DIR WORK
set -euo pipefail
src=$(cd "$1" && pwd)
work=$2
rm -rf "$work"
mkdir -p "$work/src" "$work/elsewhere"
fail() { echo "FAIL: $*" >&2; exit 1; }

# The working tree as it is (tracked and new files), not the build trees in it.
if git -C "$src" rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  (cd "$src" && git ls-files -z --cached --others --exclude-standard | xargs -0 cp --parents -t "$work/src" 2>/dev/null || true)
  [ -f "$work/src/CMakeLists.txt" ] || fail "copying the sources failed"
else
  tar -C "$src" --exclude='./build*' --exclude=./out -cf - . | tar -C "$work/src" -xf -
fi

# -O0 keeps the compile short; two_disks is cheap at any optimisation.
cmake -S "$work/src" -B "$work/build" -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG=-O0 \
  -DRATCHET_TESTS=OFF -DRATCHET_BUILD_GL=OFF \
  -DCMAKE_DISABLE_FIND_PACKAGE_GTest=ON -DCMAKE_DISABLE_FIND_PACKAGE_benchmark=ON \
  -DCMAKE_INSTALL_PREFIX="$work/prefix" > "$work/configure.log" 2>&1 || { cat "$work/configure.log"; fail "configure"; }
cmake --build "$work/build" -j 2 > "$work/build.log" 2>&1 || { tail -50 "$work/build.log"; fail "build"; }
cmake --install "$work/build" > "$work/install.log" 2>&1 || { cat "$work/install.log"; fail "install"; }

rm -rf "$work/src" "$work/build"
mv "$work/prefix" "$work/moved"
prefix=$work/moved
for f in bin/ratchet share/ratchet/assets/scenes/two_disks.json share/ratchet/assets/packings/n400.xyr \
         share/ratchet/assets/sweeps/quick.json share/ratchet/scene.schema.json share/doc/ratchet/README.md \
         share/doc/ratchet/scenes.md; do
  [ -e "$prefix/$f" ] || fail "$f was not installed"
done

cd "$work/elsewhere"
unset RATCHET_ASSETS
"$prefix/bin/ratchet" run two_disks --quiet --out run > out.txt 2>&1 || { cat out.txt; fail "ratchet run two_disks"; }
grep -q '"status": "finished"' run/summary.json || fail "summary.json does not say finished"
# A shipped scene with a packing: its path is relative to the installed scene.
"$prefix/bin/ratchet" check n400 > check.txt || fail "ratchet check n400"
grep -q "\"packing\": \"$prefix/share/ratchet/assets/packings/n400.xyr\"" check.txt \
  || fail "n400's packing is not the installed one: $(grep packing check.txt)"

# RATCHET_ASSETS wins over the installed tree, and a wrong one is named.
mkdir -p myassets/scenes
echo '{"name": "mine", "particles": {"count": 2}}' > myassets/scenes/mine.json
RATCHET_ASSETS=$PWD/myassets "$prefix/bin/ratchet" check mine > /dev/null || fail "RATCHET_ASSETS=myassets: no scene 'mine'"
set +e
RATCHET_ASSETS=$PWD/myassets "$prefix/bin/ratchet" check two_disks 2> err.txt
code=$?
RATCHET_ASSETS=/nonexistent "$prefix/bin/ratchet" check two_disks 2> err2.txt
code2=$?
set -e
[ $code = 2 ] && grep -q "shipped: mine" err.txt || fail "RATCHET_ASSETS=myassets, two_disks: exit $code, $(cat err.txt)"
[ $code2 = 2 ] && grep -q "RATCHET_ASSETS = '/nonexistent' is not a directory" err2.txt \
  || fail "RATCHET_ASSETS=/nonexistent: exit $code2, $(cat err2.txt)"
# The Python package (built when pybind11 is there, as scripts/setup.sh installs
# it): importable from the moved prefix, finding the installed scenes, and a
# run from it writes the files the installed ratchet writes.
if [ -d /usr/lib/cmake/pybind11 ]; then
  pkg=$prefix/lib/python3/dist-packages
  [ -f "$pkg/ratchet/__init__.py" ] && ls "$pkg"/ratchet/_ratchet*.so > /dev/null 2>&1 \
    || fail "the Python package was not installed in $pkg"
  PYTHONPATH=$pkg /usr/bin/python3 - "$prefix" > py.txt 2>&1 <<'PY' || { cat py.txt; fail "the installed Python package"; }
import filecmp, os, sys
import ratchet
prefix = sys.argv[1]
assert os.path.realpath(ratchet.__file__).startswith(os.path.realpath(prefix)), ratchet.__file__
s = ratchet.Scene("n400")
assert s["particles.packing"] == os.path.join(prefix, "share/ratchet/assets/packings/n400.xyr"), s["particles.packing"]
sim = ratchet.Simulation(ratchet.Scene("two_disks"), out="pyrun")
sim.prepare()
sim.run()
assert filecmp.cmp("pyrun/cycles.csv", "run/cycles.csv", shallow=False), "cycles.csv differs from the CLI's"
PY
fi
echo "installed, moved and ran two_disks from $prefix"
