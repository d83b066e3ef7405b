#!/usr/bin/env bash
# The installed wbmo, moved after installing and run from an unrelated folder (issue #14):
#   1. `cmake --install BUILD --prefix T/stage`, then the prefix is moved to T/moved;
#   2. no installed program holds the path of the source or the build tree;
#   3. from T/elsewhere: `wbmo model info`, `wbmo rollout --set all`, a tiny `wbmo benchmark`
#      and `wbmo plot` of it, and `import wbmo` when the Python module is built;
#   4. a project using find_package(wbmo) and wbmo::wbmo configures, builds and runs;
#   5. `cpack` makes the .deb, which holds the program, the data and the CMake package.
# Usage: relocated_test.sh BUILD_DIR SOURCE_DIR [--sanitized]
#   --sanitized: the build uses ASan/UBSan: the consumer is built with them too, and step 2 is
#   skipped (the sanitizers embed source locations; a sanitized build is not one to ship).
set -euo pipefail
build=$(realpath "$1")
source_dir=$(realpath "$2")
sanitized="${3:-}"
consumer_flags=""
[ "$sanitized" = "--sanitized" ] && consumer_flags="-fsanitize=address,undefined"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
unset WBMO_DATA_DIR PYTHONPATH
fail() { echo "relocated_test: FAIL: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$tmp/stage" > "$tmp/install.log"
mv "$tmp/stage" "$tmp/moved"
P="$tmp/moved"
mkdir "$tmp/elsewhere"
cd "$tmp/elsewhere"

# 2. Nothing installed that runs may name the trees it was built from.
for f in $([ -z "$sanitized" ] && echo "$P/bin/wbmo" && find "$P" -name 'wbmo*.so'); do
  for tree in "$source_dir" "$build"; do
    if grep -qF "$tree" "$f"; then fail "$f contains the path $tree"; fi
  done
done

# 3. The installed programs, from elsewhere.
"$P/bin/wbmo" model info "$P/share/wbmo/models/icub" > info.txt || fail "model info"
grep -q "mass" info.txt || fail "model info printed no mass: $(cat info.txt)"
"$P/bin/wbmo" rollout --set all > rollout.txt 2> rollout.err || fail "rollout: $(cat rollout.err)"
grep -q "set all: FEASIBLE" rollout.txt || fail "rollout --set all is not feasible: $(cat rollout.txt)"
cat > tiny.yaml <<'YAML'
problem: {name: g06}
optimization:
  algorithms:
    - {name: cobyla, label: COBYLA, budget: 20}
    - {name: ccmaes, label: CCMA-ES, budget: 20, runs: 2, initial_step: 0.1}
YAML
"$P/bin/wbmo" benchmark --config tiny.yaml --out tiny --jobs 1 --no-plots --progress none \
  > bench.txt 2>&1 || fail "benchmark: $(cat bench.txt)"
"$P/bin/wbmo" plot tiny --formats svg > plot.txt 2>&1 || fail "plot: $(cat plot.txt)"
[ -s tiny/figures/fig5_convergence.svg ] || fail "plot wrote no fig5_convergence.svg"
"$P/bin/wbmo" report tiny > report.txt 2>&1 || fail "report: $(cat report.txt)"
grep -q "<svg" tiny/report.html || fail "report.html has no inlined figure"
module=$(find "$P" -name 'wbmo*.so' -print -quit)
if [ -n "$module" ]; then
  # Debian's interpreter (the module is built for it); the shipped config from the install.
  PYTHONPATH=$(dirname "$module") /usr/bin/python3 -c "
import wbmo
t = wbmo.LiftBox('$P/share/wbmo/configs/lift_box.yaml', set='all')
r = t.evaluate(t.x0)
print('all', 'feasible' if r['feasible'] else 'infeasible')" > py.txt 2>&1 || fail "import wbmo: $(cat py.txt)"
  grep -q "^all feasible$" py.txt || fail "the installed module's roll-out of all: $(cat py.txt)"
fi

# 4. A consumer of the CMake package.
cmake -S "$source_dir/tests/install/consumer" -B consumer -DCMAKE_PREFIX_PATH="$P" \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS="$consumer_flags" -DCMAKE_EXE_LINKER_FLAGS="$consumer_flags" \
  > consumer.log 2>&1 || fail "consumer configure: $(tail -20 consumer.log)"
cmake --build consumer -j2 >> consumer.log 2>&1 || fail "consumer build: $(tail -20 consumer.log)"
./consumer/wbmo_consumer "$P/share/wbmo/models/icub" > consumer.txt || fail "consumer run"
grep -Eq "^icub mass [0-9.]+ kg$" consumer.txt || fail "consumer printed: $(cat consumer.txt)"
# 5. The .deb (CPack) holds the same tree under /usr.
(cd "$tmp" && cpack --config "$build/CPackConfig.cmake" > cpack.log 2>&1) || fail "cpack: $(tail -20 "$tmp/cpack.log")"
deb=$(find "$tmp" -maxdepth 1 -name 'wbmo_*.deb' -print -quit)
[ -n "$deb" ] || fail "cpack wrote no .deb"
dpkg-deb -f "$deb" Package | grep -qx wbmo || fail "$deb: not the wbmo package"
dpkg-deb -c "$deb" > deb.txt
for f in ./usr/bin/wbmo ./usr/share/wbmo/configs/lift_box.yaml ./usr/lib/cmake/wbmo/wbmoConfig.cmake; do
  grep -q " $f\$" deb.txt || fail "$deb has no $f"
done
echo "relocated_test: ok ($P, $(basename "$deb"))"
