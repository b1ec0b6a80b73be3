#!/usr/bin/env bash
# End-to-end test of the uavrecon container image (`make container-test`; not part of `make test`:
# the image build takes many minutes).
#
#   deploy/container-test.sh [CLI]       CLI: the host's uavrecon binary (default build/client/uavrecon)
#   deploy/container-test.sh --setup-only  steps 1 and 2 only (podman and the base image)
#
# Contract, on a Debian 12 host as root or through sudo:
#   1. installs podman, runc, debootstrap and curl when missing and writes
#      /etc/containers/containers.conf with `default_ulimits = []` when it has no such line
#      (runc may not raise resource limits on these hosts); skips whatever is already there;
#   2. makes docker.io/library/debian:bookworm with debootstrap when podman lacks it;
#   3. builds deploy/Dockerfile from the working tree as $UAVRECON_IMAGE (default
#      localhost/uavrecon:test) with runc and host networking, and prints the build time and
#      the image size;
#   4. starts it (host network, the server on two free loopback ports, a fresh named volume for
#      the data, a new tokens file mounted at /run/secrets/uavrecon-tokens), waits until the host CLI's `uavrecon health` passes, and checks: the image's
#      HEALTHCHECK names `uavrecon health` and `podman healthcheck run` passes; the server runs as
#      a non-root user; a short HELIX mission (320x240, 15 s sim) submitted with --watch by the
#      host CLI ends SUCCEEDED; `uavrecon fetch` gives a non-empty PLY; HTTP /healthz, the
#      viewer at / and its vendored three.js answer 200, the API 401 without a token;
#   5. removes the container and the volume on every exit path and prints PASS or FAIL
#      (exit 0 or 1; 2 for bad usage; 130 when interrupted). Details: docs/deploy.md.
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
setup_only=0
if [ "${1:-}" = --setup-only ]; then
  setup_only=1
  shift
fi
cli="${1:-$repo/build/client/uavrecon}"
image="${UAVRECON_IMAGE:-localhost/uavrecon:test}"
base_image="docker.io/library/debian:bookworm"
runc=/usr/sbin/runc
podman=(podman --runtime "$runc")

started=$(date +%s)
name="uavrecon-ct-$$"
volume="uavrecon-ct-data-$$"
work=""
container_started=0

log() { echo "container-test: $*" >&2; }
fail() {
  log "FAIL: $*"
  exit 1
}

cleanup() {
  local rc=$?
  set +e
  if [ "$container_started" = 1 ]; then
    if [ "$rc" != 0 ]; then
      log "server log (last 40 lines):"
      "${podman[@]}" logs --tail 40 "$name" >&2 2>&1
    fi
    "${podman[@]}" rm -f -t 5 "$name" >/dev/null 2>&1
  fi
  "${podman[@]}" volume rm -f "$volume" >/dev/null 2>&1
  [ -n "$work" ] && rm -rf "$work"
  local wall=$(($(date +%s) - started))
  if [ "$rc" = 0 ] && [ "$setup_only" = 1 ]; then
    echo "container-test: setup done (${wall} s)"
  elif [ "$rc" = 0 ]; then
    echo "container-test: PASS (${wall} s)"
  else
    echo "container-test: FAIL (exit $rc after ${wall} s)"
  fi
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

if [ $# -gt 1 ]; then
  echo "usage: deploy/container-test.sh [--setup-only] [CLI]" >&2
  exit 2
fi

if [ "$(id -u)" -eq 0 ]; then
  as_root=()
elif command -v sudo >/dev/null 2>&1; then
  as_root=(sudo)
  podman=(sudo podman --runtime "$runc")
else
  fail "must run as root or with sudo (podman images are root's here)"
fi

# ---- 1. tools and podman's configuration
install_tools() {
  local missing=() package
  for package in podman runc debootstrap curl; do
    dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing+=("$package")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    log "installing ${missing[*]}"
    "${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -qq
    "${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
  fi
  local conf=/etc/containers/containers.conf
  if [ ! -e "$conf" ]; then
    log "writing $conf (default_ulimits = []: runc may not raise resource limits here)"
    printf '[containers]\ndefault_ulimits = []\n' | "${as_root[@]}" tee "$conf" >/dev/null
  elif ! grep -q '^[[:space:]]*default_ulimits' "$conf"; then
    fail "$conf exists without a default_ulimits line: add 'default_ulimits = []' under [containers]"
  fi
}

# ---- 2. the base image, made locally (no registry is reachable here)
ensure_base_image() {
  if "${podman[@]}" image exists "$base_image"; then return; fi
  log "no $base_image: making it with debootstrap (about a minute)"
  local rootfs
  rootfs="$(mktemp -d /var/tmp/uavrecon-rootfs.XXXXXX)"
  "${as_root[@]}" debootstrap --variant=minbase bookworm "$rootfs" http://deb.debian.org/debian >/dev/null
  # The same apt sources as Debian's official image: the release, its updates and security.
  "${as_root[@]}" rm -f "$rootfs/etc/apt/sources.list"
  "${as_root[@]}" tee "$rootfs/etc/apt/sources.list.d/debian.sources" >/dev/null <<'SOURCES'
Types: deb
URIs: http://deb.debian.org/debian
Suites: bookworm bookworm-updates
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg

Types: deb
URIs: http://deb.debian.org/debian-security
Suites: bookworm-security
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
SOURCES
  "${as_root[@]}" rm -rf "$rootfs"/var/lib/apt/lists/* "$rootfs"/var/cache/apt/archives/*.deb
  "${as_root[@]}" tar -C "$rootfs" -c . | "${podman[@]}" import - "$base_image" >/dev/null
  "${as_root[@]}" rm -rf "$rootfs"
}

# A loopback port nothing listens on (probed with bash's /dev/tcp).
free_port() {
  local port
  for _ in $(seq 1 200); do
    port=$((20000 + RANDOM % 40000))
    if ! (exec 3<>"/dev/tcp/127.0.0.1/$port") 2>/dev/null; then
      echo "$port"
      return
    fi
  done
  fail "no free loopback port found"
}

# HTTP status code of GET URL (000 when nothing answers).
http_status() { curl -s -o /dev/null -w '%{http_code}' --max-time 10 "$1" || true; }

install_tools
ensure_base_image
if [ "$setup_only" = 1 ]; then
  log "podman, runc and $base_image are ready"
  exit 0
fi
[ -x "$cli" ] || fail "no host CLI at $cli: build it first (make container-test does)"
"$cli" health --help >/dev/null 2>&1 || fail "$cli has no 'health' command: rebuild it"

# ---- 3. the image
log "building $image from $repo (deploy/Dockerfile; on 2 cores the first build takes a long while)"
# The host's CA bundle goes in as the build secret npm trusts (see deploy/Dockerfile): here HTTPS
# passes a proxy whose CA only the host trusts.
build_args=(--format docker --network=host -f "$repo/deploy/Dockerfile" -t "$image")
host_ca=/etc/ssl/certs/ca-certificates.crt
[ -f "$host_ca" ] && build_args+=(--secret "id=ca-bundle,src=$host_ca")
build_started=$(date +%s)
"${podman[@]}" build "${build_args[@]}" "$repo" || fail "image build failed"
build_seconds=$(($(date +%s) - build_started))
size_bytes=$("${podman[@]}" image inspect --format '{{.Size}}' "$image") || fail "cannot inspect $image"
log "image $image built in ${build_seconds} s, size $((size_bytes / 1000000)) MB"
healthcheck=$("${podman[@]}" image inspect --format '{{json .Config.Healthcheck}}' "$image") || fail "cannot inspect $image"
case "$healthcheck" in
  *'"uavrecon","health","--server","127.0.0.1:50051"'*) ;;
  *) fail "the image's HEALTHCHECK is not 'uavrecon health --server 127.0.0.1:50051': $healthcheck" ;;
esac

# ---- 4. run it and use it from the host
work="$(mktemp -d /tmp/uavrecon-ct.XXXXXX)"
grpc_port=$(free_port)
http_port=$(free_port)
while [ "$http_port" = "$grpc_port" ]; do http_port=$(free_port); done
server="127.0.0.1:$grpc_port"
"${podman[@]}" volume create "$volume" >/dev/null
# Auth on, as the image's default command has it: a tokens file mounted as the secret.
"$repo/deploy/make-auth-tokens.sh" >"$work/tokens.txt"
chmod 644 "$work/tokens.txt"
export UAVRECON_TOKEN="$(awk '$2 == "full" {print $1; exit}' "$work/tokens.txt")"
log "starting $name: gRPC $server, HTTP 127.0.0.1:$http_port, data in volume $volume"
# Host networking (what works here), so the server binds loopback ports picked above and the
# health command follows them; the image's own HEALTHCHECK names the default port.
container_started=1
"${podman[@]}" run -d --name "$name" --network=host -v "$volume:/var/lib/uavrecon" \
  -v "$work/tokens.txt:/run/secrets/uavrecon-tokens:ro" --health-cmd "uavrecon health --server $server" \
  "$image" --grpc-address "$server" --http-address "127.0.0.1:$http_port" --workers 1 \
  --auth-tokens /run/secrets/uavrecon-tokens >/dev/null \
  || fail "podman run failed"

healthy=0
for _ in $(seq 1 120); do
  if "$cli" health --server "$server" >/dev/null 2>&1; then
    healthy=1
    break
  fi
  running=$("${podman[@]}" inspect --format '{{.State.Running}}' "$name" 2>/dev/null || echo false)
  [ "$running" = true ] || fail "the container exited before it became healthy"
  sleep 0.5
done
[ "$healthy" = 1 ] || fail "uavrecon health --server $server did not pass within 60 s"
log "healthy: host CLI's uavrecon health passed"
"${podman[@]}" healthcheck run "$name" >/dev/null || fail "podman healthcheck run (uavrecon health inside) failed"
log "healthy: podman healthcheck run passed"

server_uid=$("${podman[@]}" exec "$name" awk '/^Uid:/ {print $2}' /proc/1/status) || fail "podman exec failed"
[ -n "$server_uid" ] && [ "$server_uid" != 0 ] || fail "the server runs as uid '${server_uid}' (want non-root)"
log "server runs as uid $server_uid ($("${podman[@]}" exec "$name" id -un))"

# A short mission: the default spec at 320x240, the helix, 15 s of sim time.
"$cli" spec default >"$work/default.json"
cat >"$work/short-overrides.json" <<'SPEC'
{
  "display_name": "container-test",
  "camera": { "width_px": 320, "height_px": 240 },
  "planner": { "strategy": "HELIX" },
  "limits": { "max_sim_time_s": 15 }
}
SPEC
# validate prints the defaults with the overrides merged in: the full short spec.
"$cli" spec validate "$work/short-overrides.json" >"$work/short.json" || fail "the short spec is invalid"
mission="ct-$$"
log "submitting mission $mission (HELIX, 320x240, 15 s sim) with --watch"
mission_started=$(date +%s)
"$cli" submit "$work/short.json" --id "$mission" --watch --server "$server" \
  || fail "uavrecon submit --watch exited $? (3: the mission failed)"
mission_json=$("$cli" get "$mission" --json --server "$server") || fail "uavrecon get $mission failed"
state=$(printf '%s\n' "$mission_json" | grep -o '"state": *"[A-Z_]*"' | head -1 | grep -o '[A-Z_]*"$' | tr -d '"') || true
[ "$state" = SUCCEEDED ] || fail "mission $mission ended '$state', want SUCCEEDED"
log "mission $mission SUCCEEDED in $(($(date +%s) - mission_started)) s wall"

"$cli" fetch "$mission" -o "$work/cloud.ply" --server "$server" || fail "uavrecon fetch failed"
[ -s "$work/cloud.ply" ] || fail "fetched cloud.ply is empty"
[ "$(head -c 4 "$work/cloud.ply")" = "$(printf 'ply\n')" ] || fail "fetched cloud.ply does not start with a PLY header"
vertices=$(head -c 4096 "$work/cloud.ply" | grep -a -m1 '^element vertex' | awk '{print $3}') || true
[ "${vertices:-0}" -gt 0 ] || fail "fetched cloud.ply has no vertices (header: element vertex ${vertices:-?})"
log "fetched cloud.ply: $(stat -c %s "$work/cloud.ply") bytes, $vertices points"

status=$(http_status "http://127.0.0.1:$http_port/healthz")
[ "$status" = 200 ] || fail "GET /healthz answered $status"
status=$(http_status "http://127.0.0.1:$http_port/")
[ "$status" = 200 ] || fail "GET / (the viewer) answered $status"
curl -s --max-time 10 "http://127.0.0.1:$http_port/" | grep -q '<html' || fail "GET / is not the viewer's HTML"
status=$(http_status "http://127.0.0.1:$http_port/vendor/three/three.module.js")
[ "$status" = 200 ] || fail "GET /vendor/three/three.module.js (vendored three.js) answered $status"
log "HTTP: /healthz, / and the vendored three.js answer 200"
status=$(http_status "http://127.0.0.1:$http_port/api/v1/missions")
[ "$status" = 401 ] || fail "GET /api/v1/missions without a token answered $status, want 401"
UAVRECON_TOKEN= "$cli" list --server "$server" >/dev/null 2>&1 && fail "uavrecon list without a token succeeded"
log "auth: the API answers 401 and the CLI is refused without a token"

log "image build ${build_seconds} s, image size $((size_bytes / 1000000)) MB"
