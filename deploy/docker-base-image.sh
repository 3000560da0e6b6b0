#!/usr/bin/env bash
# Make a Debian base image for deploy/Dockerfile on a machine that reaches no image registry:
#
#   deploy/docker-base-image.sh [TAG]        (default TAG: gesture-base:bookworm)
#
# debootstrap (minbase, with python3 and its venv module) from the Debian mirror that apt is
# configured with (or DEBIAN_MIRROR), then `docker import`. An image that already has TAG is kept:
# delete it to make it anew. Needs root, debootstrap and a running Docker engine. Then build with
#   BASE_IMAGE=gesture-base:bookworm docker compose build
set -euo pipefail

tag="${1:-gesture-base:bookworm}"
suite="${DEBIAN_SUITE:-bookworm}"

if docker image inspect "$tag" >/dev/null 2>&1; then
  echo "docker-base-image: $tag exists; delete it (docker rmi $tag) to make it anew" >&2
  exit 0
fi

mirror="${DEBIAN_MIRROR:-}"
if [ -z "$mirror" ]; then
  # The first main-archive URI apt knows: deb822 .sources files first, then sources.list lines.
  mirror=$(
    { grep -hE '^URIs:' /etc/apt/sources.list.d/*.sources 2>/dev/null | awk '{print $2}'
      grep -hE '^deb ' /etc/apt/sources.list /etc/apt/sources.list.d/*.list 2>/dev/null \
        | awk '{print $2}'; } | grep -v -- '-security' | head -n 1
  )
fi
mirror="${mirror:-http://deb.debian.org/debian}"

rootfs=$(mktemp -d /var/tmp/gesture-base.XXXXXX)
trap 'rm -rf "$rootfs"' EXIT
echo "docker-base-image: debootstrap $suite from $mirror" >&2
debootstrap --variant=minbase --include=python3,python3-venv,ca-certificates \
  "$suite" "$rootfs" "$mirror" >&2
rm -rf "$rootfs"/var/lib/apt/lists/* "$rootfs"/var/cache/apt/*.bin
tar -C "$rootfs" -c . | docker import \
  --change 'ENV PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin' \
  --change 'ENV LANG=C.UTF-8' \
  --change 'CMD ["python3"]' \
  - "$tag" >/dev/null
echo "docker-base-image: made $tag" >&2
