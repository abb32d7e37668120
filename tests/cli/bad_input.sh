#!/usr/bin/env bash
# The command line's contract for bad input: exit status 2 and a message naming the key.
set -u
gouge=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail=0
expect() {  # expected status, text the message must contain, command...
  local status=$1 text=$2; shift 2
  local out
  out=$("$@" 2>&1); local rc=$?
  if [[ $rc -ne $status || "$out" != *"$text"* ]]; then
    echo "FAIL: $* -> status $rc (want $status), output: $out"; fail=1
  else
    echo "ok: $* -> $rc ($text)"
  fi
}
printf '[loading]\nnormal_stress = -1\n' > "$dir/neg.toml"
printf '[run]\nstrain = 1\n[grains]\nbogus = 2\n' > "$dir/unknown.toml"
expect 2 "loading.normal_stress" "$gouge" dem "$dir/neg.toml" -o "$dir/x.h5" --quiet
expect 2 "unknown key grains.bogus" "$gouge" dem "$dir/unknown.toml" -o "$dir/x.h5" --quiet
expect 2 "scene file not found" "$gouge" dem "$dir/missing.toml" -o "$dir/x.h5" --quiet
expect 2 "run.strain" "$gouge" dem "$dir/neg.toml" --set loading.normal_stress=1e-4 --set run.strain=0 -o "$dir/x.h5" --quiet
expect 2 "--threads" "$gouge" dem "$dir/neg.toml" --set loading.normal_stress=1e-4 --threads 0 -o "$dir/x.h5" --quiet
expect 2 "" "$gouge" no-such-verb
[[ -f "$dir/x.h5" ]] && { echo "FAIL: a refused run wrote a result file"; fail=1; }
exit $fail
