#!/usr/bin/env bash
# The include direction of coupling/'s rooms (ARCHITECTURE.md): io includes only io, analysis
# only analysis, runs io and analysis, bench runs, io and analysis; nothing below cli includes cli or bench; dem and
# continuum never include each other or coupling.
set -u
src=$1
bad=0
check() {  # room, allowed rooms...
  local room=$1; shift
  for f in "$src"/coupling/"$room"/*.[ch]pp; do
    for used in $(grep -o '#include "coupling/[a-z]*/' "$f" | sed 's|#include "coupling/||; s|/$||' | sort -u); do
      [[ " $* " == *" $used "* ]] || { echo "FAIL: $f includes coupling/$used"; bad=1; }
    done
  done
}
check io io
check analysis analysis
check runs runs io analysis
check bench bench runs io analysis
for f in "$src"/dem/*.[ch]pp; do grep -q '#include "\(continuum\|coupling\)/' "$f" && { echo "FAIL: $f"; bad=1; }; done
for f in "$src"/continuum/*.[ch]pp; do grep -q '#include "\(dem\|coupling\)/' "$f" && { echo "FAIL: $f"; bad=1; }; done
[[ $bad -eq 0 ]] && echo "rooms: ok"
exit $bad
