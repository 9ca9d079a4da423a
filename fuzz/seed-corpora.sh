#!/usr/bin/env bash
# Seeds fuzz/corpus/<target>/ (git-ignored) with the shipped files and the regression inputs.
set -euo pipefail
cd "$(dirname "$0")"
for t in cycle_csv scenario_toml set_overrides whole_run whole_run_paper; do
  mkdir -p "corpus/$t"
  cp regressions/"$t"/* "corpus/$t/" 2>/dev/null || true
done
cp ../data/cycles/*.csv corpus/cycle_csv/
cp ../scenarios/paper.toml ../vehicles/*.toml corpus/scenario_toml/
# set_overrides: each file's one-line keys as section.key=value lines, six to a seed.
for f in ../vehicles/*.toml ../scenarios/paper.toml; do
  awk '/^\[/ { gsub(/[][]/, ""); sub(/ *#.*/, ""); s = $0 "."; next }
       /^[a-z_]+ *=/ { sub(/ +#.*/, ""); k = $1; sub(/^[^=]*= */, ""); print s k "=" $0 }' "$f" |
    split -l 6 - "corpus/set_overrides/$(basename "$f" .toml)-"
done
: > corpus/whole_run/empty          # an empty input keeps every value of the files
: > corpus/whole_run_paper/empty
