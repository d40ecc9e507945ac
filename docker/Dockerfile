# grainstormd in a container. Build from the repository root:
#   docker build -f docker/Dockerfile -t grainstorm .
# (podman: `podman build --format docker ...`, or the OCI format drops the HEALTHCHECK;
# scripts/container-check.sh builds, runs and checks it.) The build stage runs the README's
# scripts, with the packages and the preset of the two programs alone (scripts/install-deps.sh
# --build, the `image` preset: no tests, no benchmarks).

FROM debian:bookworm AS build
WORKDIR /src
# Dependencies first: this layer stays cached until the package list changes.
COPY scripts/install-deps.sh scripts/install-deps.sh
RUN scripts/install-deps.sh --build && rm -rf /var/lib/apt/lists/*
COPY . .
RUN scripts/build.sh image

FROM debian:bookworm-slim AS runtime
# Only the shared libraries the two binaries link (ldd build/release/server/grainstormd).
RUN apt-get update -qq \
    && apt-get install -y -qq --no-install-recommends libspdlog1.10 libfmt9 libsqlite3-0 \
       libpq5 \
    && rm -rf /var/lib/apt/lists/* \
    && groupadd --system grainstorm \
    && useradd --system --gid grainstorm --home-dir /var/lib/grainstorm --create-home grainstorm
COPY --from=build /src/build/image/server/grainstormd /usr/local/bin/grainstormd
COPY --from=build /src/build/image/client/grainstorm /usr/local/bin/grainstorm
COPY --from=build /src/scenes /usr/local/share/grainstorm/scenes

USER grainstorm
VOLUME ["/var/lib/grainstorm"]
EXPOSE 7878 8080
ENV GRAINSTORM_SERVER=127.0.0.1:7878
# Inside a container the daemon must listen on all interfaces to be reachable through a published
# port; publish it on the host's loopback (compose.yaml does) or set --token-file.
ENTRYPOINT ["/usr/local/bin/grainstormd", "--listen", "0.0.0.0", "--port", "7878", \
            "--http-port", "8080", "--data", "/var/lib/grainstorm"]
HEALTHCHECK --interval=30s --timeout=5s --start-period=5s --retries=3 \
    CMD ["/usr/local/bin/grainstorm", "info", "--server", "127.0.0.1:7878"]
