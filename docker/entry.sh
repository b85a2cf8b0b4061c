#!/bin/sh
# aquafel-entry ROLE ARGS...: one role in a container (docker/compose.yaml). Runs
# aquafel-ROLE ARGS --out /results/roles/TAG (TAG = server, or ROLE-HOSTNAME for the scaled
# roles: their ids come from the server), forwards SIGTERM/SIGINT to it, and when it has exited
# writes TAG/wire.json: the bytes and packets on the container's eth0, read in its own network
# namespace (what `aquafel-run --isolate` reports per host). A node or vehicle then waits, at
# most AQUAFEL_LINGER_S seconds (default 20), for the server's result, so that
# `--abort-on-container-exit` ends the run when the server is done, not when the first
# vehicle leaves. Exit status: the role's.
set -u
role=${1:?usage: aquafel-entry ROLE ARGS...}
shift
tag=$role
[ "$role" = server ] || tag=$role-$(hostname)
out=/results/roles/$tag
mkdir -p "$out"
"aquafel-$role" "$@" --out "$out" &
child=$!
stop=
trap 'stop=1; kill -TERM $child 2>/dev/null' TERM INT
while :; do
  wait $child
  rc=$?
  kill -0 $child 2>/dev/null || break
done
n=/sys/class/net/eth0/statistics
printf '{"tag": "%s", "role": "%s", "hostname": "%s", "exit_code": %d, "tx_bytes": %s, "rx_bytes": %s, "tx_packets": %s, "rx_packets": %s}\n' \
  "$tag" "$role" "$(hostname)" "$rc" "$(cat $n/tx_bytes)" "$(cat $n/rx_bytes)" "$(cat $n/tx_packets)" \
  "$(cat $n/rx_packets)" > "$out/wire.json"
if [ "$role" != server ]; then
  i=0
  while [ -z "$stop" ] && [ ! -e /results/roles/server/result.json ] && [ $i -lt $((${AQUAFEL_LINGER_S:-20} * 5)) ]; do
    sleep 0.2
    i=$((i + 1))
  done
fi
exit $rc
