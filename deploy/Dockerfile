# The uavrecon service as one image: uavrecon-server, the uavrecon CLI and the web viewer.
#
# Contract:
#   - built from the repository root as context (see .dockerignore):
#       podman --runtime /usr/sbin/runc build --format docker --network=host -f deploy/Dockerfile -t uavrecon .
#     (`--format docker` keeps the HEALTHCHECK; add --secret id=ca-bundle,src=FILE behind a
#     TLS-intercepting proxy, see the npm step; `docker build -f deploy/Dockerfile -t uavrecon .`
#     where a Docker engine runs)
#   - runs uavrecon-server as the non-root user `uavrecon` (uid and gid 10001), data in the VOLUME
#     /var/lib/uavrecon, gRPC on 0.0.0.0:50051 and HTTP + viewer on 0.0.0.0:8080, bearer tokens
#     from /run/secrets/uavrecon-tokens (mount it: a server reachable from other machines
#     refuses to start without tokens; deploy/make-auth-tokens.sh writes one);
#     arguments after the image name replace CMD (the addresses and the tokens), so give them
#     again when adding others: ... uavrecon --grpc-address 0.0.0.0:50051 --http-address 0.0.0.0:8080
#     --auth-tokens /run/secrets/uavrecon-tokens --workers 4 (and --tls-cert/--tls-key for TLS)
#   - healthy when `uavrecon health --server 127.0.0.1:50051` exits 0 (grpc.health.v1 SERVING)
#   - stopping: the server drains running missions for --grace-period-s (30 s), so stop with a
#     longer timeout (podman stop -t 40) or they are killed and re-run on the next start.
# Details: docs/deploy.md, section Container.

# ---- build stage: the -dev packages, a Release build without tests and benchmarks, the viewer
FROM debian:bookworm AS build
ARG JOBS=2
WORKDIR /src
# One package list for the host and the image: deploy/install-deps.sh.
COPY deploy/install-deps.sh deploy/
RUN bash deploy/install-deps.sh --build-only
# The viewer's npm packages (three.js only: the test-only devDependencies are left out).
# The optional build secret `ca-bundle` (PEM) is trusted by npm on top of Debian's CAs, for
# networks whose HTTPS goes through an intercepting proxy:
#   --secret id=ca-bundle,src=/etc/ssl/certs/ca-certificates.crt   (the host's bundle)
# It is mounted for this step only and does not end up in any layer.
COPY web/package.json web/package-lock.json web/.npmrc web/
RUN --mount=type=secret,id=ca-bundle \
    if [ -f /run/secrets/ca-bundle ]; then export NODE_EXTRA_CA_CERTS=/run/secrets/ca-bundle; fi \
 && npm ci --prefix web --omit=dev --no-audit --no-fund
COPY . .
# The build tree lives in a cache mount so that a rebuild after a source change compiles only
# what changed; the outputs are copied out to /out in the same step.
RUN --mount=type=cache,target=/build \
    node web/scripts/vendor.mjs \
 && cmake -S . -B /build -DCMAKE_BUILD_TYPE=Release \
      -DUAVRECON_BUILD_TESTS=OFF -DUAVRECON_BUILD_BENCH=OFF \
 && cmake --build /build -j "$JOBS" --target uavrecon-server uavrecon \
 && install -D -m 755 -t /out/bin /build/server/uavrecon-server /build/client/uavrecon \
 && strip /out/bin/* \
 && mkdir -p /out/share/uavrecon/web \
 && cp -r web/*.html web/css web/js web/vendor /out/share/uavrecon/web/

# ---- runtime stage: the shared libraries, the two binaries and the viewer's static files
FROM debian:bookworm
# The runtime package list is runtime_packages in deploy/install-deps.sh (one place for every
# Debian package name); the check below fails the build when it misses a library.
COPY deploy/install-deps.sh /tmp/install-deps.sh
RUN bash /tmp/install-deps.sh --runtime \
 && rm -rf /var/lib/apt/lists/* /tmp/install-deps.sh
COPY --from=build /out/ /usr/local/
RUN for binary in /usr/local/bin/uavrecon-server /usr/local/bin/uavrecon; do \
      if ldd "$binary" | grep 'not found'; then \
        echo "a shared library of $binary is missing: add its package to runtime_packages in deploy/install-deps.sh" >&2; \
        exit 1; \
      fi; \
    done \
 && groupadd --gid 10001 uavrecon \
 && useradd --uid 10001 --gid 10001 --no-create-home --home-dir /var/lib/uavrecon --shell /usr/sbin/nologin uavrecon \
 && install -d -o uavrecon -g uavrecon -m 750 /var/lib/uavrecon

USER uavrecon
WORKDIR /var/lib/uavrecon
VOLUME /var/lib/uavrecon
EXPOSE 50051 8080
HEALTHCHECK --interval=30s --timeout=10s --start-period=20s --retries=3 \
  CMD ["uavrecon", "health", "--server", "127.0.0.1:50051"]
ENTRYPOINT ["uavrecon-server", "--data-dir", "/var/lib/uavrecon", "--web-dir", "/usr/local/share/uavrecon/web"]
CMD ["--grpc-address", "0.0.0.0:50051", "--http-address", "0.0.0.0:8080", "--auth-tokens", "/run/secrets/uavrecon-tokens"]
