#!/usr/bin/env bash
# Real clouds from Debian's python3-pcl package (PCL tutorial data, BSD), fetched by
# package name and unpacked into build/external/pcldata/. Nothing is committed.
set -euo pipefail
cd "$(dirname "$0")/.."
dest=build/external/pcldata
files="table_scene_mug_stereo_textured.pcd correspondence_grouping/milk_cartoon_all_small_clorox.pcd
  correspondence_grouping/milk.pcd table_scene_lms400.pcd"
have=1
for f in $files; do [ -f "$dest/$(basename "$f")" ] || have=0; done
if [ "$have" = 1 ]; then exit 0; fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
if ! (cd "$tmp" && apt-get download python3-pcl >/dev/null 2>&1); then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -q >/dev/null
  (cd "$tmp" && apt-get download python3-pcl >/dev/null)
fi
dpkg-deb -x "$tmp"/python3-pcl_*.deb "$tmp/x"
src="$tmp/x/usr/share/doc/python3-pcl/examples/pcldata/tutorials"
mkdir -p "$dest"
for f in $files; do
  if [ -f "$src/$f.gz" ]; then gunzip -c "$src/$f.gz" > "$dest/$(basename "$f")"; else cp "$src/$f" "$dest/"; fi
done
echo "fetch-pcl-data: $(ls "$dest" | tr '\n' ' ')"
