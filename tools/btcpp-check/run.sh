#!/usr/bin/env bash
# Developer check: runs every engine-only tree (trees/demo.yaml and tests/btcpp/*.yaml) in
# BehaviorTree.CPP itself and writes what it did to tests/fixtures/btcpp/, which tests/btcpp.rs
# compares with arbor's run in CI. Needs cmake, g++ and a BehaviorTree.CPP source tree:
#
#   git clone https://github.com/BehaviorTree/BehaviorTree.CPP && git -C BehaviorTree.CPP checkout 4.10.0
#   tools/btcpp-check/run.sh BehaviorTree.CPP
#
# BT.CPP is built (static, no Groot2/SQLite/tools) under target/btcpp-check/; nothing of it is
# committed. Takes ~8 minutes the first time on 2 cores, seconds after.
set -euo pipefail
src=$(realpath "${1:?usage: tools/btcpp-check/run.sh BTCPP_SOURCE_DIR}")
cd "$(dirname "$0")/../.."
root=$PWD
work=$root/target/btcpp-check
out=$root/tests/fixtures/btcpp
mkdir -p "$work/build" "$out"

cmake -S "$src" -B "$work/build" -DCMAKE_BUILD_TYPE=Release -DBTCPP_SHARED_LIBS=OFF \
    -DBTCPP_BUILD_TOOLS=OFF -DBTCPP_EXAMPLES=OFF -DBUILD_TESTING=OFF \
    -DBTCPP_GROOT_INTERFACE=OFF -DBTCPP_SQLITE_LOGGING=OFF >"$work/cmake.log"
cmake --build "$work/build" -j2 >"$work/build.log"
version=$(sed -n 's/^CMAKE_PROJECT_VERSION:STATIC=//p' "$work/build/CMakeCache.txt")
g++ -std=c++17 -O2 -DBTCPP_LIBRARY_VERSION="\"$version\"" -I"$src/include" \
    tools/btcpp-check/driver.cpp "$work/build/libbehaviortree_cpp.a" \
    "$work/build/3rdparty/tinyxml2/libtinyxml2.a" "$work/build/3rdparty/minitrace/libminitrace.a" \
    -lpthread -ldl -o "$work/btcpp-check"

cargo build --release --bin run-tree -q
for tree in trees/demo.yaml tests/btcpp/*.yaml; do
    name=$(basename "$tree" .yaml)
    rate=$(sed -n 's/^rate_hz: *//p' "$tree")
    period_ms=$(( 1000 / rate ))
    target/release/run-tree export "$tree" --to btcpp -o "$work/$name.xml"
    # Written whole or not at all: into the work folder, then moved.
    "$work/btcpp-check" "$work/$name.xml" "$period_ms" 100000 "$work/$name.btlog" "$work/$name.json"
    mv "$work/$name.btlog" "$out/$name.btlog"
    mv "$work/$name.json" "$out/$name.json"
    echo "$tree: $(grep -o '"status":"[A-Z]*","ticks":[0-9]*' "$out/$name.json")"
done
