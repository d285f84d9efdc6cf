#!/usr/bin/env bash
# The whole release suite twice at once, from two checkouts on one machine: this one and a clone
# of its HEAD in DIR (made if missing). Both are built first, one after the other, so that the
# two suites then run side by side (2 x ctest -j2 on the same cores, each with its own ROS master,
# Slurm cluster and temporary folders). Prints each checkout's ctest summary; fails if either does.
#   tools/two_checkouts.sh [DIR]     (default /tmp/vgrasp-second-checkout)
set -euo pipefail
cd "$(dirname "$0")/.."
here=$(pwd)
other=${1:-/tmp/vgrasp-second-checkout}
[ -d "$other/.git" ] || git clone -q "$here" "$other"
git -C "$other" fetch -q "$here" HEAD && git -C "$other" checkout -q --detach FETCH_HEAD
./tools/build.sh release >/dev/null
(cd "$other" && ./tools/build.sh release >/dev/null)
start=$SECONDS
./tools/test.sh >"$here/build/two_checkouts_a.log" 2>&1 &
a=$!
(cd "$other" && ./tools/test.sh) >"$here/build/two_checkouts_b.log" 2>&1 &
b=$!
rc=0
wait $a || rc=1
wait $b || rc=1
for f in a b; do
  echo "checkout $f ($( [ $f = a ] && echo "$here" || echo "$other" )):"
  grep -E "tests passed|tests failed|^test.sh" "$here/build/two_checkouts_$f.log" | sed 's/^/  /'
  grep -E "\(Failed\)|\(Timeout\)|\*\*\*" "$here/build/two_checkouts_$f.log" | sed 's/^/  /' || true
done
echo "both suites side by side: $((SECONDS - start)) s"
exit $rc
