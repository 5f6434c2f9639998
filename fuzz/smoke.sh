#!/bin/sh
# A short fuzzing smoke run: builds the targets (no sanitizer, so stable Rust needs no flags),
# then runs each for SECONDS (default 20) from its committed seeds, with the limits of the long
# campaigns (docs/fuzzing.md). The corpus grows in a scratch folder, not in fuzz/corpus/.
# Exits non-zero if a target crashes, hangs over 1 s or allocates over 256 MB; the input that
# did it is in fuzz/artifacts/<target>/.
#
#     fuzz/smoke.sh            # all five targets, 20 s each
#     fuzz/smoke.sh 60 tree    # one target, a minute
set -eu
cd "$(dirname "$0")"
seconds=${1:-20}
if [ $# -gt 0 ]; then shift; fi
targets=${*:-tree scene urdf onnx ticklog}
nice -n 15 cargo fuzz build -O -s none --target-dir target/nosan
bin=target/nosan/$(rustc -vV | sed -n 's/^host: //p')/release
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
status=0
for t in $targets; do
    mkdir -p "$work/$t" "artifacts/$t"
    echo "== $t: $seconds s"
    if ! nice -n 15 "$bin/$t" -max_total_time="$seconds" -rss_limit_mb=256 -malloc_limit_mb=256 \
        -timeout=1 -dict="dict/$t.dict" -print_final_stats=1 -artifact_prefix="artifacts/$t/" \
        "$work/$t" "corpus/$t" > "$work/$t.log" 2>&1; then
        status=1
        grep -E "ERROR|panicked|Test unit written|==arbor-fuzz==" "$work/$t.log" || tail -20 "$work/$t.log"
    fi
    grep -E "DONE|stat::number_of_executed_units|stat::peak_rss_mb" "$work/$t.log" || true
done
exit $status
