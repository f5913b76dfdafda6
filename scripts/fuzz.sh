#!/usr/bin/env bash
# Fuzzes the loaders of the user's files (fuzz/: scenario, dataset spec, samples CSV) with clang's
# libFuzzer: builds the `fuzz` preset into build-fuzz/, then runs each target for SECONDS (default
# 60) with a fixed seed, seeded from the committed examples (scenes/**/*.yaml, fuzz/seeds/ and the
# CSV files under tests/; fuzz/seeds/scenario_*.yaml seed the scenario loader alone). The corpora
# grow in a scratch folder, never in this checkout. Fails when
# a target finds an input that crashes, leaks, trips a sanitizer, hangs (10 s) or throws anything
# but UserError; the input is kept as build-fuzz/findings/<target>-crash-<sha1> (or leak-, timeout-)
# and reproduced with `build-fuzz/sm7_fuzz_<target> FILE` run in a copy of scenes/datasets/.
# Usage: scripts/fuzz.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
[[ $seconds =~ ^[1-9][0-9]*$ ]] || { echo "fuzz: SECONDS must be a whole number > 0, got '$seconds'" >&2; exit 2; }

cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j2

build=$PWD/build-fuzz
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
# The loaders read the input from fuzz_input.yaml in the current folder (fuzz/fuzz_input.hpp): a
# copy of scenes/datasets/, where a dataset spec's `scene: ../paper/no_obstacle.yaml` resolves.
cp -r scenes "$scratch/scenes"
mkdir -p "$scratch/corpus/scenario" "$scratch/corpus/dataset_spec" "$scratch/corpus/samples_csv" \
  "$build/findings"
cp scenes/*/*.yaml fuzz/seeds/scenario_*.yaml "$scratch/corpus/scenario/"
cp scenes/*/*.yaml "$scratch/corpus/dataset_spec/"
find fuzz/seeds tests -name '*.csv' -exec cp -t "$scratch/corpus/samples_csv/" {} +

export ASAN_OPTIONS=abort_on_error=0:detect_leaks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS=suppressions=$PWD/tests/lsan.supp
passed=0 failed=0
for target in scenario dataset_spec samples_csv; do
  log=$build/fuzz-$target.log
  if (cd "$scratch/scenes/datasets" &&
    "$build/sm7_fuzz_$target" -seed=1 -max_total_time="$seconds" -runs=5000000 -timeout=10 \
      -print_final_stats=1 -artifact_prefix="$build/findings/$target-" \
      "$scratch/corpus/$target") >"$log" 2>&1; then
    passed=$((passed + 1))
    echo "fuzz: $target: $(grep -m1 -E '^stat::number_of_executed_units' "$log" | awk '{print $2}') inputs" \
      "in ${seconds} s at most, $(ls "$scratch/corpus/$target" | wc -l) in the corpus, no finding"
  else
    failed=$((failed + 1))
    echo "fuzz: $target FAILED (log: $log):" >&2
    tail -n 60 "$log" >&2
  fi
done
echo "fuzz: $passed passed, $failed failed"
((failed == 0))
