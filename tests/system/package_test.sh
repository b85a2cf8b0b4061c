#!/usr/bin/env bash
# Builds the Debian packages, checks that aquafel-vehicle ships its binary, config and systemd unit,
# installs it into a scratch root (dpkg -x) and verifies the unit there with systemd-analyze.
# Usage: package_test.sh BUILD_DIR
set -euo pipefail
build=${1:?usage: package_test.sh BUILD_DIR}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
(cd "$build" && cpack -G DEB -B "$work/pkg" >/dev/null)
deb=$(ls "$work"/pkg/aquafel-vehicle_*.deb)
listing=$(dpkg -c "$deb")
for f in ./usr/bin/aquafel-vehicle ./etc/aquafel/vehicle.yaml ./etc/aquafel/pki/README ./usr/lib/systemd/system/aquafel-vehicle.service \
         ./etc/default/aquafel-vehicle ./usr/share/aquafel/scenarios/maps/ypacarai.geojson; do
  grep -q " $f\$" <<<"$listing" || { echo "FAIL: $deb lacks $f"; exit 1; }
done
dpkg-deb -f "$deb" Depends | grep -q libfastrtps2.9 || { echo "FAIL: no Fast DDS dependency"; exit 1; }
root="$work/root"
dpkg -x "$deb" "$root"
# systemd-analyze verify needs the standard targets in the root to resolve the unit's dependencies.
cp -n /usr/lib/systemd/system/*.target /usr/lib/systemd/system/*.slice "$root/usr/lib/systemd/system/" 2>/dev/null || true
systemd-analyze verify --root="$root" aquafel-vehicle.service
"$root/usr/bin/aquafel-vehicle" --help | grep -q "Usage" || { echo "FAIL: the packaged binary does not run"; exit 1; }
# The packaged config is a valid scenario once the map path points into the scratch root.
sed "s|/usr/share/aquafel|$root/usr/share/aquafel|" "$root/etc/aquafel/vehicle.yaml" > "$work/vehicle.yaml"
out=$("$root/usr/bin/aquafel-vehicle" --scenario "$work/vehicle.yaml" --id 9 2>&1 || true)
grep -q "outside the fleet" <<<"$out" || { echo "FAIL: the packaged config does not load: $out"; exit 1; }
# DDS Security is on: without its identity the packaged vehicle names what is missing.
out=$(AQUAFEL_PKI="$work/no-pki" "$root/usr/bin/aquafel-vehicle" --scenario "$work/vehicle.yaml" --id 0 2>&1 || true)
grep -q "PKI folder $work/no-pki does not exist" <<<"$out" || { echo "FAIL: no clear PKI error: $out"; exit 1; }
echo "package ok: $(basename "$deb")"
