#!/usr/bin/env bash
# Builds the container image with podman and runs a sweep in containers: one coordinator
# and two worker containers, host networking, the image's loopback DDS template
# (/opt/dpwsweep/dds/loopback.xml), a private service name and DDS domain so that
# nothing else on the machine is disturbed. Checks the DB (every job done, both workers
# took part), the workers' health check and their clean stop.
#
# Usage (as root, Debian 12): bash scripts/container-test.sh
# Installs podman, runc and debootstrap if missing, and makes a bookworm base image once
# (debootstrap --variant=minbase, cached as localhost/bookworm-base) because no registry
# can be reached. The image build runs apt-get against Debian's archive: slow (minutes)
# and it needs that network, which is why CI (.ci/run) does not run this script.
# Environment: IMAGE (default localhost/dpwsweep:test), SPEC (a file under examples/,
# default quickstart.toml), KEEP=1 keeps the containers and the volume on exit.
set -euo pipefail
cd "$(dirname "$0")/.."

IMAGE=${IMAGE:-localhost/dpwsweep:test}
SPEC=${SPEC:-quickstart.toml}
BASE_IMAGE=localhost/bookworm-base
t0=$(date +%s)
log() { echo "container-test [$(($(date +%s) - t0)) s]: $*"; }
die() { echo "container-test: error: $*" >&2; exit 1; }

[ "$(id -u)" -eq 0 ] || die "run as root (podman, debootstrap)"

# --- podman, as ENVIRONMENT.md describes it for these machines --------------------------
missing=()
for p in podman runc debootstrap; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  log "installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq "${missing[@]}" >/dev/null
fi
if ! grep -qs default_ulimits /etc/containers/containers.conf; then
  mkdir -p /etc/containers
  printf '[containers]\ndefault_ulimits = []\n' >> /etc/containers/containers.conf
fi
P=(podman --runtime runc --cgroup-manager=cgroupfs)
# Without systemd podman cannot schedule health-check timers and says so on every
# container start and removal; the check is run by hand below, so drop that line.
exec 2> >(grep --line-buffered -v 'unable to get systemd connection' >&2)

if ! "${P[@]}" image exists "$BASE_IMAGE"; then
  log "making $BASE_IMAGE with debootstrap (once)"
  rootfs=$(mktemp -d)
  debootstrap --variant=minbase bookworm "$rootfs" http://deb.debian.org/debian >/dev/null
  # As debian:bookworm-slim: no downloaded .debs or package caches (~100 MB) in the base.
  rm -rf "$rootfs"/var/cache/apt/archives/*.deb "$rootfs"/var/cache/apt/*.bin "$rootfs"/var/lib/apt/lists/*
  tar -C "$rootfs" -c . | "${P[@]}" import --quiet - "$BASE_IMAGE:latest" >/dev/null
  rm -rf "$rootfs"
fi

# --- the image ------------------------------------------------------------------------------
log "building $IMAGE from docker/Dockerfile (BASE=$BASE_IMAGE)"
# Docker format: OCI images have no HEALTHCHECK.
build_log=/tmp/dpwsweep-image-build.log
if ! "${P[@]}" build --network host --format docker --build-arg BASE="$BASE_IMAGE" \
    -t "$IMAGE" -f docker/Dockerfile . > "$build_log" 2>&1; then
  tail -n 40 "$build_log"
  die "the image build failed (whole log: $build_log)"
fi
grep -E '(STEP [0-9]+/[0-9]+: FROM|^runtime packages:)' "$build_log" | sed 's/^/  /'
log "image size: $("${P[@]}" image inspect --format '{{.Size}}' "$IMAGE" | awk '{printf "%.0f MB", $1/1e6}')"
"${P[@]}" run --rm "$IMAGE" sh -c 'id -un; dpw-coordinator --version; dpw-worker --version' \
  | tr '\n' ' ' | sed 's/^/container-test: user, versions: /'; echo
# The 3-D room renders inside the image (OSMesa + OpenCV runtime libraries present).
room=$("${P[@]}" run --rm "$IMAGE" dpw-worker run-one --task room3d --lambda 0.5 --seed 1 \
  --episodes 3 2>&1 >/dev/null | grep -v 'unable to get systemd connection') ||
  die "room3d run-one failed in the image: $room"
echo "container-test: in the image: $room"
# render: the video and PNG writers (a module loaded on first use) work in the image too.
render=$("${P[@]}" run --rm "$IMAGE" sh -c 'dpw-worker render --task room3d --seed 1 \
  --episodes 0 --max-steps 5 --out /tmp/ep && ls -s /tmp/ep.avi /tmp/ep.png' 2>&1 |
  grep -v 'unable to get systemd connection') || die "render failed in the image: $render"
echo "container-test: in the image: $render" | tr '\n' ' '; echo

# --- a sweep in containers --------------------------------------------------------------
run=ct$$
service=container-test-$$
domain=$((220 + $$ % 12))  # tests use 1-214; 220-231 is this script's
vol=$run-db
dds=(--dds-config file:///opt/dpwsweep/dds/loopback.xml --service "$service" --domain "$domain")
cleanup() {
  if [ "${KEEP:-0}" = 1 ]; then
    echo "container-test: kept containers $run-* and volume $vol"
    return
  fi
  "${P[@]}" rm -f -t 0 "$run-w1" "$run-w2" "$run-c" >/dev/null 2>&1 || true
  "${P[@]}" volume rm -f "$vol" >/dev/null 2>&1 || true
}
trap cleanup EXIT
"${P[@]}" volume create "$vol" >/dev/null

log "starting workers $run-w1, $run-w2 (service $service, domain $domain)"
for w in w1 w2; do
  "${P[@]}" run -d --name "$run-$w" --network host "$IMAGE" \
    dpw-worker --slots 1 --name "$run-$w" "${dds[@]}" >/dev/null
done

log "running the coordinator: sweep examples/$SPEC"
set +e
timeout 300 "${P[@]}" run --name "$run-c" --network host -v "$vol:/data" "$IMAGE" \
  dpw-coordinator sweep "/opt/dpwsweep/examples/$SPEC" --db /data/results.db \
  --local-workers 0 "${dds[@]}" > "/tmp/$run-coordinator.out" 2>&1
rc=$?
set -e
tail -n 14 "/tmp/$run-coordinator.out"
[ "$rc" -eq 0 ] || die "the coordinator exited with $rc (output: /tmp/$run-coordinator.out)"
for w in w1 w2; do
  "${P[@]}" logs "$run-$w" 2>&1 | grep -q 'serving with' || die "worker $run-$w never served"
done

# The worker containers are healthy (heartbeat fresh) while they serve.
for w in w1 w2; do
  "${P[@]}" healthcheck run "$run-$w" >/dev/null || die "worker $run-$w is not healthy"
done
log "health check: both workers healthy"

# --- the DB --------------------------------------------------------------------------------
status=$("${P[@]}" run --rm -v "$vol:/data" "$IMAGE" dpw-coordinator status --db /data/results.db)
echo "$status"
echo "$status" | grep -qE '^sweep .*: done$' || die "the sweep is not done"
total=$(echo "$status" | sed -nE 's/.*jobs: ([0-9]+) total, ([0-9]+) done.*/\1/p')
done_=$(echo "$status" | sed -nE 's/.*jobs: ([0-9]+) total, ([0-9]+) done.*/\2/p')
[ -n "$total" ] && [ "$total" = "$done_" ] || die "not every job is done ($done_ of $total)"
if command -v sqlite3 >/dev/null; then
  db="$("${P[@]}" volume inspect --format '{{.Mountpoint}}' "$vol")/results.db"
  workers=$(sqlite3 "file:$db?mode=ro" "SELECT count(DISTINCT worker) FROM jobs WHERE state = 'done'")
  rows=$(sqlite3 "file:$db?mode=ro" "SELECT count(*) FROM curve")
  log "DB: $done_ of $total jobs done by $workers workers, $rows curve rows"
  [ "$workers" -eq 2 ] || die "expected both worker containers to do jobs, got $workers"
fi

# SIGTERM: the workers stop cleanly (exit 0).
"${P[@]}" stop -t 20 "$run-w1" "$run-w2" >/dev/null
for w in w1 w2; do
  code=$("${P[@]}" inspect --format '{{.State.ExitCode}}' "$run-$w")
  [ "$code" -eq 0 ] || die "worker $run-$w exited with $code on SIGTERM"
done
log "workers stopped cleanly; PASS"
