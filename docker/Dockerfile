# dpwsweep: one image with dpw-coordinator and dpw-worker (see docs/deploy.md).
#   docker build -f docker/Dockerfile -t dpwsweep .            (from the repository root)
#   podman build --format docker --build-arg BASE=localhost/bookworm-base -f docker/Dockerfile .
# BASE must be Debian 12 (bookworm); the default is Docker Hub's slim image.
ARG BASE=debian:bookworm-slim

# --- build: the -dev packages, a Release build of the two executables -----------------
FROM ${BASE} AS build
ENV DEBIAN_FRONTEND=noninteractive
COPY scripts/install-deps.sh /src/scripts/install-deps.sh
RUN bash /src/scripts/install-deps.sh && rm -rf /var/lib/apt/lists/*
COPY . /src
RUN cmake -S /src -B /build -G Ninja -DCMAKE_BUILD_TYPE=Release \
          -DDPW_BUILD_TESTS=OFF -DDPW_BUILD_BENCH=OFF \
 && cmake --build /build -j "$(nproc)" --target dpw-coordinator dpw-worker \
 && cmake --install /build --prefix /opt/dpwsweep --strip \
 && /opt/dpwsweep/bin/dpw-worker --version
# The runtime stage installs exactly the packages that own the libraries the binaries
# load (by ldd), so that linking a new library never needs an edit here.
RUN set -e; \
    for b in /opt/dpwsweep/bin/* /opt/dpwsweep/lib/*.so; do ldd "$b"; done > /tmp/ldd; \
    if grep -q "not found" /tmp/ldd; then cat /tmp/ldd >&2; exit 1; fi; \
    awk '$3 ~ /^\// {print $3}' /tmp/ldd | sort -u > /tmp/libs; \
    : > /tmp/pkgs; \
    while read -r lib; do \
      real=$(readlink -f "$lib"); \
      pkg=$(dpkg -S "$real" 2>/dev/null || dpkg -S "${real#/usr}" 2>/dev/null) \
        || { echo "no package owns $lib" >&2; exit 1; }; \
      echo "${pkg%%:*}" >> /tmp/pkgs; \
    done < /tmp/libs; \
    sort -u /tmp/pkgs > /opt/dpwsweep/runtime-packages; \
    echo "runtime packages:" $(cat /opt/dpwsweep/runtime-packages)

# --- runtime: the two executables, the examples, the DDS templates, a non-root user ---
FROM ${BASE}
# Anything else the image should have, e.g. --build-arg EXTRA_PACKAGES="sqlite3 iproute2".
ARG EXTRA_PACKAGES=""
ENV DEBIAN_FRONTEND=noninteractive
COPY --from=build /opt/dpwsweep /opt/dpwsweep
RUN apt-get update -qq \
 && apt-get install -y -qq --no-install-recommends $(cat /opt/dpwsweep/runtime-packages) ${EXTRA_PACKAGES} \
 && rm -rf /var/lib/apt/lists/* \
 && useradd --system --uid 10001 --user-group --create-home --home-dir /home/dpw dpw \
 && mkdir -p /data && chown dpw:dpw /data
COPY examples/ /opt/dpwsweep/examples/
COPY docker/dds/ /opt/dpwsweep/dds/
COPY docker/healthcheck.sh /opt/dpwsweep/bin/dpw-healthcheck
# DPW_HEARTBEAT: the file a running dpw-worker or dpw-coordinator sweep/resume touches
# about once a second; dpw-healthcheck reports unhealthy when it is older than 15 s.
ENV PATH=/opt/dpwsweep/bin:$PATH \
    DPW_HEARTBEAT=/tmp/dpw-heartbeat
USER dpw
WORKDIR /data
VOLUME /data
HEALTHCHECK --interval=30s --timeout=5s --start-period=30s --retries=3 CMD ["dpw-healthcheck"]
# A worker by default; `dpw-coordinator sweep …` for the coordinator.
CMD ["dpw-worker"]
