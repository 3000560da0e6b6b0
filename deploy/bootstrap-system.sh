#!/usr/bin/env bash
# Install the Debian packages the project needs that are not installed yet (checked with dpkg).
#
#   deploy/bootstrap-system.sh [all|nova|animator]      (default: all)
#
# `all` (what `make` runs) adds the packages the tests need; a service's name (what its image
# runs) installs only that service's.
# As root it installs them with apt-get (no sudo needed: CI and image builds run as root). As any
# other user it names the missing packages and the command to install them, and exits 0, so that
# `make` goes on. Where there is no dpkg (not Debian or Ubuntu) it says so and exits 0.
#
# To add a package, add one line to the list of the service that needs it.
set -euo pipefail

COMMON_PACKAGES=(
)
NOVA_PACKAGES=(
  espeak-ng  # the 'espeak' speech format, POST /v1/speech and G2P phonemes for the face (libespeak-ng via ctypes)
)
ANIMATOR_PACKAGES=(
  libosmesa6  # offscreen OpenGL on the CPU for the png/mp4 previews (pyrender, PYOPENGL_PLATFORM=osmesa)
  chromium    # headless browser for the tests that play .vrm/.vrma in three-vrm (playwright-core drives it)
)
# What the tests need beyond the services (target `all` only; the images never get these).
TEST_PACKAGES=(
  docker.io       # tests/docker: the Docker engine that builds the images and runs the stack
  docker-compose  # tests/docker: Compose v1, used where the `docker compose` plugin is missing
  debootstrap     # tests/docker: the local base image (deploy/docker-base-image.sh)
  chromium        # headless browser: three.js reads the face's morph targets (playwright-core drives it); tests/browser (Playwright for Python)
)

target="${1:-all}"
case "$target" in
  all | nova | animator) ;;
  *)
    echo "usage: $0 [all|nova|animator]" >&2
    exit 2
    ;;
esac

# ${list[@]+"${list[@]}"} expands an empty list to nothing, even under `set -u` in old bash.
wanted=(${COMMON_PACKAGES[@]+"${COMMON_PACKAGES[@]}"})
if [ "$target" != animator ]; then
  wanted+=(${NOVA_PACKAGES[@]+"${NOVA_PACKAGES[@]}"})
fi
if [ "$target" != nova ]; then
  wanted+=(${ANIMATOR_PACKAGES[@]+"${ANIMATOR_PACKAGES[@]}"})
fi
if [ "$target" = all ]; then
  wanted+=(${TEST_PACKAGES[@]+"${TEST_PACKAGES[@]}"})
fi

if [ "${#wanted[@]}" -eq 0 ]; then
  exit 0
fi

if ! command -v dpkg >/dev/null 2>&1; then
  echo "bootstrap-system: no dpkg on this machine; make sure these are installed: ${wanted[*]}" >&2
  exit 0
fi

missing=()
for package in "${wanted[@]}"; do
  if ! dpkg -s "$package" 2>/dev/null | grep -q '^Status: install ok installed$'; then
    missing+=("$package")
  fi
done

if [ "${#missing[@]}" -eq 0 ]; then
  exit 0
fi

if [ "$(id -u)" -ne 0 ]; then
  echo "bootstrap-system: missing Debian packages: ${missing[*]}" >&2
  echo "bootstrap-system: install them with: sudo apt-get install -y ${missing[*]}" >&2
  exit 0
fi

echo "bootstrap-system: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
