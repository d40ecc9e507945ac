#!/usr/bin/env bash
# A throwaway PostgreSQL cluster for the tests. `start DIR` creates one in DIR and starts it,
# listening on a Unix socket in DIR only (no TCP port), as an unprivileged user: the caller, or
# `nobody` when the caller is root (PostgreSQL refuses to run as root). Its superuser is
# "grainstorm", trusted on the socket. `stop DIR` stops it and removes DIR.
set -euo pipefail
action="${1:?usage: pg-test-cluster.sh start|stop DIR}"
dir="${2:?usage: pg-test-cluster.sh start|stop DIR}"
bin="$(ls -d /usr/lib/postgresql/*/bin 2>/dev/null | sort -V | tail -n 1)"
[ -n "$bin" ] || bin="$(dirname "$(command -v pg_ctl)")"
as_owner() {
  if [ "$(id -u)" -eq 0 ]; then runuser -u nobody -- "$@"; else "$@"; fi
}
case "$action" in
  start)
    [ -e "$dir/PG_VERSION" ] && as_owner "$bin/pg_ctl" -D "$dir" -m immediate stop >/dev/null 2>&1 || true
    rm -rf "$dir"
    mkdir -p "$dir"
    [ "$(id -u)" -eq 0 ] && chown nobody "$dir"
    as_owner "$bin/initdb" -D "$dir" -U grainstorm --auth=trust --no-sync >/dev/null
    # fsync off unless GRAINSTORM_PG_FSYNC=on: a test kills daemons, never this server, and the
    # tests run faster; a benchmark measures what a user's server does.
    as_owner "$bin/pg_ctl" -D "$dir" -l "$dir/server.log" -w \
      -o "-k $dir -c listen_addresses='' -c fsync=${GRAINSTORM_PG_FSYNC:-off} -c max_connections=300" \
      start >/dev/null
    echo "postgresql:///postgres?host=$dir&user=grainstorm"
    ;;
  stop)
    if [ -e "$dir/PG_VERSION" ]; then
      as_owner "$bin/pg_ctl" -D "$dir" -m fast -w stop >/dev/null || true
    fi
    rm -rf "$dir"
    ;;
  *) echo "usage: pg-test-cluster.sh start|stop DIR" >&2; exit 2 ;;
esac
