# srblab container image: multi-stage on Debian 12 (bookworm).
# The build stage installs the one package list (scripts/install-deps.sh), builds Release and
# runs the test suite (the sanitizer pass of scripts/test.sh is left to CI); it needs no network
# but apt's, so the one test labelled `network` (the OpenAPI lint, which installs its linter
# from the npm registry) is left to CI too. The runtime stage carries only the runtime libraries, the binary, fonts and
# examples, and runs as a non-root user. The image is built and run by hand, not in CI:
# scripts/container-test.sh builds it with podman or docker and checks the running container
# (docs/DEPLOY.md "Build and test the image").
# The build stage's ctest includes the PostgreSQL tests: tests/deploy/with_postgres.sh starts a
# throwaway server as the `postgres` user that the postgresql package creates.
FROM debian:bookworm AS build
WORKDIR /src
COPY scripts/install-deps.sh scripts/install-deps.sh
RUN bash scripts/install-deps.sh && rm -rf /var/lib/apt/lists/*
COPY . .
RUN cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DSRBLAB_WERROR=ON -DSRBLAB_BUILD_BENCH=OFF \
 && cmake --build build -j"$(nproc)" \
 && ctest --test-dir build --output-on-failure -j"$(nproc)" -LE network

FROM debian:bookworm AS runtime
COPY scripts/install-deps.sh /tmp/install-deps.sh
RUN bash /tmp/install-deps.sh --runtime && rm -rf /var/lib/apt/lists/* /tmp/install-deps.sh \
 && groupadd --system --gid 10001 srblab \
 && useradd --system --uid 10001 --gid 10001 --home-dir /data --shell /usr/sbin/nologin srblab \
 && mkdir -p /data && chown 10001:10001 /data
COPY --from=build /src/build/server/srblab /usr/local/bin/srblab
COPY --from=build /src/examples /usr/share/srblab/examples
# Numeric, so that Kubernetes' runAsNonRoot can verify it without reading /etc/passwd.
USER 10001:10001
# srblab serve reads its flags' fallbacks from the environment, so the command carries no flags:
# `-e SRBLAB_PORT=9000` moves both the server and the health check, which reads the same variable.
ENV SRBLAB_HOST=0.0.0.0 SRBLAB_PORT=8080 SRBLAB_DATA_DIR=/data
VOLUME /data
EXPOSE 8080
HEALTHCHECK --interval=30s --timeout=3s --start-period=5s \
  CMD curl -fsS "http://127.0.0.1:${SRBLAB_PORT:-8080}/healthz" || exit 1
CMD ["srblab", "serve"]
