# selpd container image. Build from the repository root:
#
#   docker build -f docker/Dockerfile -t selp .
#   docker run --rm -p 8080:8080 selp
#
# BASE_IMAGE is any Debian 12 (bookworm) image: debian:12 by default, or a
# local one where no registry can be reached (scripts/test-containers.sh
# makes one with debootstrap). The build stage installs only what building
# needs (scripts/packages.txt above its "#@ test-only" line) and builds with
# scripts/build.sh; the runtime stage holds the two binaries, selpd and the
# selp command (batch evaluation jobs run it from the same image), and
# exactly the Debian packages that own the shared libraries they link.
ARG BASE_IMAGE=debian:12

FROM ${BASE_IMAGE} AS build
WORKDIR /src
COPY scripts/packages.txt scripts/install-deps.sh scripts/
RUN scripts/install-deps.sh --build-only && rm -rf /var/lib/apt/lists/*
COPY . .
# RelWithDebInfo (-O2), the build CI tests, then stripped; g++ 12's -O3 gives
# false -Wrestrict warnings on std::string code.
RUN scripts/build.sh --build-dir /build --target selpd --target selp \
      -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSELP_BUILD_TESTS=OFF \
      -DSELP_BUILD_BENCH=OFF \
 && strip /build/bin/selpd /build/bin/selp \
 && /build/bin/selpd --version && /build/bin/selp --version
# The runtime packages: the owners of every shared library the binaries load
# (ldd), so a new dependency cannot be forgotten here.
RUN scripts/runtime-packages.sh /build/bin/selpd /build/bin/selp \
      >/build/runtime-packages.txt \
 && cat /build/runtime-packages.txt

FROM ${BASE_IMAGE} AS runtime
COPY --from=build /build/runtime-packages.txt /tmp/
# The user and its group have the same fixed id (10001), which the
# Kubernetes manifests name; /reports belongs to it, so a fresh volume
# mounted there is writable by the evaluation job (Docker copies the
# directory's owner into a new named volume).
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      $(cat /tmp/runtime-packages.txt) curl ca-certificates \
 && rm -rf /var/lib/apt/lists/* /tmp/runtime-packages.txt \
 && groupadd --system --gid 10001 selp \
 && useradd --system --uid 10001 --gid 10001 --no-create-home \
      --shell /usr/sbin/nologin selp \
 && install -d -o 10001 -g 10001 -m 0755 /reports
COPY --from=build /build/bin/selpd /build/bin/selp /usr/local/bin/
USER 10001:10001
EXPOSE 8080
# For the daemon; evaluation jobs run the same image and switch it off
# (compose: `healthcheck: disable: true`; Kubernetes ignores it).
HEALTHCHECK --interval=15s --timeout=3s --start-period=5s --retries=3 \
  CMD curl -fsS http://127.0.0.1:8080/healthz || exit 1
# Configuration: SELP_* environment variables or a mounted --config file
# (server/CONFIG.md); flags given here win over both.
CMD ["selpd", "--host", "0.0.0.0", "--port", "8080"]
