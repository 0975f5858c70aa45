#!/usr/bin/env bash
# Installs every Debian 12 package fala needs to build, run and test.
# Idempotent: packages already present are left alone. Needs root (or sudo).
set -euo pipefail

PACKAGES=(
  # toolchain
  build-essential cmake pkg-config git clang clang-format libclang-rt-14-dev
  # tests
  libgtest-dev libgmock-dev
  # math, data files, CLI
  libglm-dev libeigen3-dev libboost-math-dev libnlopt-cxx-dev libnlopt-dev
  libtomlplusplus-dev nlohmann-json3-dev libcli11-dev libssl-dev
  # heads, images, rendering, windows, GUI
  libtinygltf-dev libopenimageio-dev openimageio-tools libglfw3-dev libegl-dev libgl-dev
  libgles-dev libegl-mesa0 libgl1-mesa-dri libimgui-dev
  # audio, video, speech
  libsndfile1-dev libavformat-dev libavcodec-dev libavutil-dev libswscale-dev
  libswresample-dev libopenal-dev libopenal1 libespeak-ng-dev espeak-ng-data
  # storage, plots
  libsqlite3-dev sqlite3 libplplot-dev plplot-driver-cairo
  # GUI tests without a display; statistics oracle
  xvfb xauth xdotool x11-apps r-base-core r-cran-lme4
  # the voting window's font (accented Latin letters of the protocols' orthography)
  fonts-dejavu-core
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages already installed"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null; then SUDO=sudo; else
    echo "install-deps: need root (or sudo) to install: ${missing[*]}" >&2; exit 1
  fi
fi

echo "install-deps: installing ${#missing[@]} package(s): ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
# Check every name first, so a missing one is reported clearly rather than
# as an apt-get failure in the middle of a long list.
unknown=()
for p in "${missing[@]}"; do
  if ! apt-cache show "$p" >/dev/null 2>&1; then unknown+=("$p"); fi
done
if [ ${#unknown[@]} -ne 0 ]; then
  echo "install-deps: these packages are not in the configured Debian archive: ${unknown[*]}" >&2
  echo "install-deps: fala needs Debian 12 (bookworm) with the main component enabled." >&2
  exit 1
fi
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-deps: done"
