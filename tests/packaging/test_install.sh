#!/usr/bin/env bash
# Installs the build into a fresh prefix, builds examples/score_design against it with
# find_package(feasiflow), and checks that the example and the installed CLI give the same scores
# and verdicts for the installed sample designs.
# Usage: test_install.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1 source=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix
cmake --install "$build" --prefix "$prefix" > "$work/install.log"
cmake -S "$source/examples/score_design" -B "$work/example" -DCMAKE_PREFIX_PATH="$prefix" > "$work/configure.log"
cmake --build "$work/example" > "$work/build.log"
samples=$prefix/share/feasiflow/samples
[ -x "$prefix/bin/feasiflow" ] || { echo "no installed CLI"; exit 1; }
status=0
"$work/example/score_design" "$samples/model" "$samples"/assemblies/*/ > "$work/example.txt" || status=$?
[ "$status" -eq 0 ] || [ "$status" -eq 3 ] || { echo "score_design exited $status"; cat "$work/example.txt"; exit 1; }
status=0
"$prefix/bin/feasiflow" --quiet score "$samples"/assemblies/*/ --model "$samples/model" --json > "$work/cli.json" || status=$?
[ "$status" -eq 0 ] || [ "$status" -eq 3 ] || [ "$status" -eq 5 ] || { echo "feasiflow score exited $status"; exit 1; }
python3 - "$work/example.txt" "$work/cli.json" "$samples" <<'PY'
import glob, json, sys
example = {}
for line in open(sys.argv[1]):
    name, _, log_q, _, delta, verdict = line.split()
    example[name] = (float(log_q), verdict == "feasible")
cli = {d["design"]: (d["score"], d["score"] >= d["delta"]) for d in json.load(open(sys.argv[2]))["designs"]}
assert example.keys() == cli.keys() and len(cli) == len(glob.glob(sys.argv[3] + "/assemblies/*/")), (example, cli)
for name, (log_q, feasible) in cli.items():
    assert abs(example[name][0] - log_q) <= 1e-4 * max(1.0, abs(log_q)), (name, example[name], log_q)
    assert example[name][1] == feasible, name
print("example and CLI agree on", len(cli), "designs")
PY
