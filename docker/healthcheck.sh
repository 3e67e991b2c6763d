#!/bin/sh
# dpw-healthcheck: healthy iff the container's dpw-worker, or dpw-coordinator sweep /
# resume, touched its heartbeat file ($DPW_HEARTBEAT) within $DPW_HEALTH_MAX_AGE seconds
# (default 15). Both touch it about once a second from their event loops, so a hung loop
# turns the container unhealthy, not only a dead process.
f=${DPW_HEARTBEAT:-/tmp/dpw-heartbeat}
max=${DPW_HEALTH_MAX_AGE:-15}
if [ ! -f "$f" ]; then
  echo "unhealthy: no heartbeat file $f (no dpw-worker or dpw-coordinator sweep running?)"
  exit 1
fi
age=$(( $(date +%s) - $(stat -c %Y "$f") ))
if [ "$age" -gt "$max" ]; then
  echo "unhealthy: heartbeat $f is ${age} s old (more than ${max} s)"
  exit 1
fi
echo "healthy: heartbeat ${age} s old"
