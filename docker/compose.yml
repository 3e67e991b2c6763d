# A coordinator and N workers on one Docker (or Podman) host; see docs/deploy.md.
# From the repository root:
#
#   docker compose -f docker/compose.yml up --build --scale worker=4 --exit-code-from coordinator
#
# The coordinator runs the sweep examples/$DPW_SPEC (default quickstart.toml) into the
# named volume `results` (/data/results.db) and exits when it is done, which (with
# --exit-code-from) stops the workers too. Run it again and it skips every done job.
# Read the results with
#
#   docker compose -f docker/compose.yml run --rm --no-deps coordinator \
#       dpw-coordinator results --db /data/results.db
#
# DDS: every container sits on the private bridge network `dpw` (its eth0) and discovers
# the others by multicast over that bridge (--interface eth0: the LAN configuration with a
# 3 s lease). Nothing outside this compose project can join; for workers on other hosts
# run the containers with host networking instead (docs/deploy.md, "Containers").
#
# Settings (environment or an .env file beside this one): DPW_SPEC, DPW_SERVICE (the
# service instance, default compose), DPW_DOMAIN (DDS domain, default 0),
# DPW_WORKER_SLOTS (job threads per worker container, default 1: scale with
# --scale worker=N instead), DPW_BASE (the base image to build on), DPW_IMAGE.
name: dpwsweep

x-build: &build
  context: ..
  dockerfile: docker/Dockerfile
  args:
    BASE: ${DPW_BASE:-debian:bookworm-slim}

services:
  coordinator:
    build: *build
    image: ${DPW_IMAGE:-localhost/dpwsweep:latest}
    command: >-
      dpw-coordinator sweep /spec/${DPW_SPEC:-quickstart.toml} --db /data/results.db
      --local-workers 0 --interface eth0
      --service ${DPW_SERVICE:-compose} --domain ${DPW_DOMAIN:-0}
    volumes:
      - results:/data
      - ../examples:/spec:ro
    networks: [dpw]
    stop_grace_period: 30s  # SIGTERM: stop assigning, flush the DB (then `resume`)

  worker:
    build: *build
    image: ${DPW_IMAGE:-localhost/dpwsweep:latest}
    command: >-
      dpw-worker --slots ${DPW_WORKER_SLOTS:-1} --interface eth0
      --service ${DPW_SERVICE:-compose} --domain ${DPW_DOMAIN:-0}
    networks: [dpw]
    restart: unless-stopped
    stop_grace_period: 30s  # SIGTERM: running jobs are reported interrupted, reassigned

volumes:
  results:

networks:
  dpw:
    driver: bridge
