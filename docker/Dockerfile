# roverlink container image: rover-vehicle, rover-operator, rover-bridge.
#
#   docker build --network host -f docker/Dockerfile -t roverlink/roverlink:local .
#
# The build context is the repo root (see /.dockerignore). No registry is used
# anywhere: BASE_IMAGE is a local Debian bookworm image made with debootstrap +
# `docker import` (docker/smoke-test.sh builds it; docs/CONTAINERS.md shows how).
# `--network host` because this workplace allows traffic to loopback only (and the
# daemon the smoke test starts has no bridge network); apt inside RUN needs the mirror.
#
# Stages:
#   build    toolchain + every -dev package (scripts/setup.sh), builds the three
#            executables only (no tests, no benchmarks) and strips them.
#   runtime  (default) bookworm + the runtime shared libraries + the binaries,
#            config/, missions/, docker/dds/, a non-root user, docker/entrypoint.sh.
ARG BASE_IMAGE=roverlink/bookworm-base:local

# ---------------------------------------------------------------------------
FROM ${BASE_IMAGE} AS build
ENV DEBIAN_FRONTEND=noninteractive LANG=C.UTF-8
# The package list lives in one place: the project's own set-up script. Copied on
# its own so this (slow) layer is cached until the package list changes.
COPY scripts/setup.sh /src/scripts/setup.sh
RUN bash /src/scripts/setup.sh && apt-get clean && rm -rf /var/lib/apt/lists/*

# Only what CMake reads (the image configures without tests), so a change in docs/,
# scripts/, tests/ or docker/ does not invalidate the compile layer.
COPY CMakeLists.txt /src/
COPY cmake/ /src/cmake/
COPY common/ /src/common/
COPY security/ /src/security/
COPY idl/ /src/idl/
COPY vehicle/ /src/vehicle/
COPY operator/ /src/operator/
COPY bridge/ /src/bridge/
COPY drivers/ /src/drivers/
# ROVER_TARGETS: which executables to build (all three, the simulator's plant module that
# rover-vehicle loads for `--plant sim`, and rover-keystore by default; the smoke test can
# narrow it while a component is missing). JOBS: parallel compile jobs.
ARG ROVER_TARGETS="rover_vehicle rover_plant_sim rover_sim_app rover_operator rover_bridge rover_keystore"
ARG JOBS=2
ARG BUILD_TYPE=Release
# Tests are not configured here: they run on the host (scripts/test.sh), and the
# --target list below compiles only the three executables.
RUN cmake -S /src -B /build -G Ninja \
        -DCMAKE_BUILD_TYPE=${BUILD_TYPE} \
        -DROVERLINK_BUILD_TESTS=OFF -DROVERLINK_BUILD_BENCHMARKS=OFF -DROVERLINK_WERROR=OFF \
    && cmake --build /build -j ${JOBS} --target ${ROVER_TARGETS} \
    && mkdir -p /out/bin \
    && for exe in /build/bin/rover-*; do strip --strip-unneeded -o "/out/bin/${exe##*/}" "$exe"; done \
    && mkdir -p /out/lib/roverlink/plants \
    && for m in /build/lib/roverlink/plants/*.so; do strip --strip-unneeded -o "/out/lib/roverlink/plants/${m##*/}" "$m"; done \
    && ls -l /out/bin /out/lib/roverlink/plants

# ---------------------------------------------------------------------------
FROM ${BASE_IMAGE} AS runtime
ENV DEBIAN_FRONTEND=noninteractive LANG=C.UTF-8
# Runtime libraries only: the Debian packages that own the binaries' `ldd` output
# (found with `dpkg -S` on each library; their own dependencies come along).
#   Fast DDS 2.9 + Fast CDR (+ foonathan-memory, tinyxml2, ssl: Fast DDS's own deps)
#   spdlog/fmt (logging), tomlplusplus (config), zstd/lz4 (MCAP chunks),
#   OpenCV 4.6 core/imgproc/imgcodecs/videoio (operator dashboard PNG/AVI).
RUN apt-get update -qq \
    && apt-get install -y -qq --no-install-recommends \
        libfastrtps2.9 libfastcdr1 \
        libspdlog1.10 libfmt9 libtomlplusplus3 \
        libzstd1 liblz4-1 \
        libopencv-core406 libopencv-imgproc406 libopencv-imgcodecs406 libopencv-videoio406 \
    && apt-get clean && rm -rf /var/lib/apt/lists/* /var/cache/debconf/*-old /var/log/*

COPY --from=build /out/bin/ /usr/local/bin/
# Plant modules: lib/roverlink/plants beside the executables' bin/ (docs/VEHICLE.md "Plants").
COPY --from=build /out/lib/roverlink/plants/ /usr/local/lib/roverlink/plants/
COPY config/ /opt/roverlink/config/
COPY missions/ /opt/roverlink/missions/
COPY docker/dds/ /opt/roverlink/dds/
COPY docker/entrypoint.sh /usr/local/bin/roverlink-entrypoint

# Fail the image build, not the first run, when a shared library is missing.
RUN set -e; for exe in /usr/local/bin/rover-* /usr/local/lib/roverlink/plants/*.so; do \
        if ldd "$exe" | grep -q 'not found'; then echo "missing libraries for $exe:"; ldd "$exe" | grep 'not found'; exit 1; fi; \
    done

# Non-root. Fixed uid/gid so bind-mounted output folders can be prepared on the
# host (chown 10001:10001) and every container can open the others' Fast DDS
# shared-memory segments under `ipc: host`.
RUN groupadd --gid 10001 rover && useradd --uid 10001 --gid 10001 --create-home --shell /usr/sbin/nologin rover \
    && mkdir -p /data/snapshots /data/recordings && chown -R rover:rover /data
USER rover
WORKDIR /data
ENTRYPOINT ["/usr/local/bin/roverlink-entrypoint"]
CMD ["--help"]
