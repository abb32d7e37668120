#!/usr/bin/env bash
# `cmake --install` into a temporary prefix: from outside the source tree the installed
# `gouge` runs (units, a continuum solve, a plot through the installed plot script) and
# /usr/bin/python3 imports the installed module from PREFIX/lib/python3.X/dist-packages.
set -u
build=$1
source_dir=$2
prefix=$(mktemp -d)
work=$(mktemp -d)
trap 'rm -rf "$prefix" "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
cmake --install "$build" --prefix "$prefix" > "$work/install.log" 2>&1 || { cat "$work/install.log"; fail "cmake --install"; }
[[ -x "$prefix/bin/gouge" ]] || fail "no $prefix/bin/gouge"
[[ -f "$prefix/share/gouge/gouge_plot.py" ]] || fail "no installed plot script"
cd "$work"
"$prefix/bin/gouge" units | grep -q "1.5" || fail "gouge units"
printf '[layer]\nthickness = 24\n[loading]\ninertial_number = 3e-2\n' > s.toml
"$prefix/bin/gouge" solve s.toml -o s.h5 --quiet > /dev/null || fail "gouge solve"
"$prefix/bin/gouge" plot s.h5 -o fig > plot.log 2>&1 || { cat plot.log; fail "gouge plot"; }
ls fig/*.png > /dev/null 2>&1 || fail "no figure"
module_dir=$(ls -d "$prefix"/lib/python3.*/dist-packages 2>/dev/null | head -1)
[[ -n "$module_dir" ]] || fail "no Python module under $prefix/lib/python3.*/dist-packages"
PYTHONPATH="$module_dir" /usr/bin/python3 -c "
import gouge, sys
assert gouge.__file__.startswith(sys.argv[1]), gouge.__file__
r = gouge.solve({'layer': {'thickness': 24}, 'loading': {'inertial_number': 3e-2}})
assert r.state == 'steady', r.state
" "$prefix" || fail "import gouge from the installed module"
echo "install: ok ($prefix)"
