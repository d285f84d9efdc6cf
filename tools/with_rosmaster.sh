#!/usr/bin/env bash
# Runs a command with a ROS master: the one at ROS_MASTER_URI if it answers, else a fresh rosmaster
# (Debian's python3-rosmaster) on a free local port for the command's lifetime.
set -euo pipefail
if [ -n "${ROS_MASTER_URI:-}" ] && /usr/bin/python3 -c "import rosgraph,sys; sys.exit(0 if rosgraph.is_master_online() else 1)" 2>/dev/null; then
  exec "$@"
fi
port=$(/usr/bin/python3 -c "import socket; s=socket.socket(); s.bind(('127.0.0.1',0)); print(s.getsockname()[1])")
export ROS_MASTER_URI="http://127.0.0.1:${port}"
export ROS_IP=127.0.0.1
export ROS_LOG_DIR="${ROS_LOG_DIR:-$(mktemp -d)}"
rosmaster --core -p "$port" >"$ROS_LOG_DIR/rosmaster.log" 2>&1 &
master=$!
trap 'kill $master 2>/dev/null; wait $master 2>/dev/null || true' EXIT
for _ in $(seq 100); do
  /usr/bin/python3 -c "import rosgraph,sys; sys.exit(0 if rosgraph.is_master_online() else 1)" 2>/dev/null && break
  sleep 0.1
done
/usr/bin/python3 -c "import rosgraph,sys; sys.exit(0 if rosgraph.is_master_online() else 1)" ||
  { echo "with_rosmaster.sh: rosmaster did not start (see $ROS_LOG_DIR/rosmaster.log)" >&2; exit 1; }
echo "with_rosmaster.sh: ROS master at $ROS_MASTER_URI" >&2
"$@"
