# selpd container image. Build from the repository root:
#
#   docker build -f docker/Dockerfile -t selp .
#   docker run --rm -p 8080:8080 selp
#
# The build stage installs exactly the packages CI uses (scripts/packages.txt,
# through scripts/install-deps.sh) and builds with scripts/build.sh; the
# runtime stage holds only the shared libraries and the two binaries: selpd
# and the selp command (batch evaluation jobs run it from the same image).

FROM debian:12 AS build
WORKDIR /src
COPY scripts/packages.txt scripts/install-deps.sh scripts/
RUN scripts/install-deps.sh && rm -rf /var/lib/apt/lists/*
COPY . .
# RelWithDebInfo (-O2), the build CI tests, then stripped; g++ 12's -O3 gives
# false -Wrestrict warnings on std::string code.
RUN scripts/build.sh --build-dir /build --target selpd --target selp \
      -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSELP_BUILD_TESTS=OFF \
      -DSELP_BUILD_BENCH=OFF \
 && strip /build/bin/selpd /build/bin/selp \
 && /build/bin/selpd --version && /build/bin/selp --version

FROM debian:12 AS runtime
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      libcpp-httplib0.11 libspdlog1.10 libfmt9 libode8 \
      libssl3 zlib1g libbrotli1 libgvc6 curl ca-certificates \
 && rm -rf /var/lib/apt/lists/* \
 && useradd --system --uid 10001 --user-group --no-create-home \
      --shell /usr/sbin/nologin selp
COPY --from=build /build/bin/selpd /build/bin/selp /usr/local/bin/
USER selp:selp
EXPOSE 8080
HEALTHCHECK --interval=15s --timeout=3s --start-period=5s --retries=3 \
  CMD curl -fsS http://127.0.0.1:8080/healthz || exit 1
# Configuration: SELP_* environment variables or a mounted --config file
# (server/CONFIG.md); flags given here win over both.
CMD ["selpd", "--host", "0.0.0.0", "--port", "8080"]
