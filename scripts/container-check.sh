#!/usr/bin/env bash
# Builds the container image and checks it as a user would: started with a volume, the demo scene
# submitted from the host and run to success, the health check and the non-root user, a stop that
# re-queues a running job from its checkpoint, and a start that goes on with it.
# Usage: scripts/container-check.sh   (docker when its daemon answers, else podman;
#   GRAINSTORM_ENGINE=podman to choose)
#
# It needs the host's CLI (scripts/build.sh release) and port 7878 free: the container shares the
# host's network. The base images come from the engine's local store; where no registry is
# reachable, it makes debian:bookworm and debian:bookworm-slim from Debian's packages with
# mmdebstrap (`mmdebstrap --variant=minbase bookworm - | podman import - debian:bookworm`).
# Podman builds with --format docker (the OCI format drops HEALTHCHECK) and --isolation chroot,
# and runs with --runtime runc and explicit --ulimit, which nested containers need.
set -euo pipefail
cd "$(dirname "$0")/.."
engine="${GRAINSTORM_ENGINE:-$(docker info >/dev/null 2>&1 && echo docker || echo podman)}"
cli="$PWD/build/release/client/grainstorm"
image=grainstorm:check
name="grainstorm-check-$$"
volume="grainstorm-check-$$"
export GRAINSTORM_SERVER=127.0.0.1:7878
build_flags=() run_flags=()
if [ "$engine" = podman ]; then
  build_flags=(--format docker --isolation chroot)
  # Limits a container may set here: no higher than the host's open files, and a process count
  # below podman's default, which this kernel refuses.
  run_flags=(--runtime runc --ulimit "nofile=$(ulimit -Sn):$(ulimit -Hn)" --ulimit nproc=4096:4096)
fi
step() { echo "== $*"; }
ok() { echo "ok: $*"; }
fail() {
  [ -s "${engine_log:-}" ] && tail -20 "$engine_log" >&2
  echo "FAILED: $*" >&2
  exit 1
}
# Polls `$@` until it succeeds (the event this script waits for), for at most $1 seconds.
until_true() {
  local limit=$1; shift
  for _ in $(seq "$((limit * 10))"); do "$@" >/dev/null 2>&1 && return 0; sleep 0.1; done
  return 1
}
cleanup() {
  "$engine" rm -f "$name" >/dev/null 2>&1 || true
  "$engine" volume rm -f "$volume" >/dev/null 2>&1 || true
}
trap cleanup EXIT

[ -x "$cli" ] || fail "$cli is missing: scripts/build.sh release"
"$cli" info >/dev/null 2>&1 && fail "something answers on $GRAINSTORM_SERVER already"

step "$engine $("$engine" --version | awk '{print $NF}'): base images"
for base in debian:bookworm debian:bookworm-slim; do
  if ! "$engine" image inspect "$base" >/dev/null 2>&1; then
    if "$engine" image inspect debian:bookworm >/dev/null 2>&1; then
      "$engine" tag debian:bookworm "$base"  # minbase is as slim as bookworm-slim
    else
      command -v mmdebstrap >/dev/null || fail "no $base and no mmdebstrap to make it"
      echo "making $base with mmdebstrap (minbase)"
      mmdebstrap --quiet --variant=minbase bookworm - | "$engine" import - "$base" >/dev/null 2>&1
    fi
  fi
  ok "$base"
done

step "build $image"
start=$(date +%s)
"$engine" build "${build_flags[@]}" -f docker/Dockerfile -t "$image" . >/tmp/"$name"-build.log 2>&1 \
  || { tail -30 /tmp/"$name"-build.log; fail "the build"; }
ok "built in $(( $(date +%s) - start )) s, $("$engine" image inspect "$image" --format '{{.Size}}' | awk '{printf "%.0f MB", $1 / 1e6}')"
health=$("$engine" image inspect "$image" --format '{{json .Config.Healthcheck}}')
[ "$health" != "null" ] && [ -n "$health" ] || fail "the image has no HEALTHCHECK"
ok "HEALTHCHECK kept: $health"

step "run with volume $volume"
"$engine" volume create "$volume" >/dev/null
# The engine's own complaints (podman without systemd cannot schedule the health check: this
# script runs it) go to a log shown on failure.
engine_log=/tmp/"$name"-engine.log
"$engine" run -d --name "$name" --network host "${run_flags[@]}" \
  -v "$volume":/var/lib/grainstorm "$image" >/dev/null 2>>"$engine_log"
healthy() {
  if [ "$engine" = podman ]; then podman healthcheck run "$name"; else
    [ "$(docker inspect "$name" --format '{{.State.Health.Status}}')" = healthy ]; fi
}
until_true 60 healthy || { "$engine" logs "$name"; fail "not healthy"; }
ok "healthy"
user=$("$engine" exec "$name" id -un) uid=$("$engine" exec "$name" id -u)
[ "$user" = grainstorm ] && [ "$uid" != 0 ] || fail "runs as $user ($uid)"
ok "runs as $user (uid $uid)"

step "the demo scene, submitted from the host"
"$cli" submit scenes/demo.json --id check-demo --watch >/tmp/"$name"-demo.txt \
  || fail "the demo job did not succeed"
ok "check-demo succeeded: $(grep -m1 'particle-steps/s' /tmp/"$name"-demo.txt | tr -s ' ')"

step "stop while a job runs, start again"
sed 's/"steps": 30000/"steps": 3000000/' scenes/demo.json >/tmp/"$name"-long.json
"$cli" submit /tmp/"$name"-long.json --id check-long >/dev/null
# Whole outputs are captured before grep reads them: grep -q may stop reading early, and with
# pipefail the writer's SIGPIPE would fail the test.
status_json() { "$cli" status check-long --json; }
running_past() {
  local now; now=$(status_json)
  [[ $now == *'"state":"running"'* ]] && [ "$(sed 's/.*"step":\([0-9]*\).*/\1/' <<<"$now")" -gt 100000 ]
}
until_true 300 running_past || fail "check-long never ran past step 100000"
"$engine" stop -t 60 "$name" >/dev/null 2>>"$engine_log"
log=$("$engine" logs "$name" 2>&1)
stopping=$(grep -m1 'signal 15' <<<"$log" | cut -d' ' -f3-)
[[ $stopping == *re-queued* ]] || { echo "$log"; fail "the stop did not re-queue the job"; }
ok "stopped: $stopping"
"$engine" start "$name" >/dev/null 2>>"$engine_log"
until_true 60 healthy || fail "not healthy after the start"
resumed() { [[ $(status_json) == *'"resumed_from_step":'[1-9]* ]]; }
until_true 60 resumed || fail "check-long did not go on from its checkpoint"
ok "started again: check-long $("$cli" status check-long | tr -s ' ')"
ok "resumed from step $(status_json | sed 's/.*"resumed_from_step":\([0-9]*\).*/\1/')"
"$cli" cancel check-long >/dev/null
ok "check-demo still there: $("$cli" status check-demo | tr -s ' ')"
step "all checks passed"
