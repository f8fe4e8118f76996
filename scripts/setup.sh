#!/usr/bin/env bash
# Installs every Debian package that the build, the tests, rendering, video and plots need.
# Idempotent: installs only what is missing, and says what it installs. Uses sudo when not root.
set -euo pipefail

packages=(
  build-essential cmake git pkg-config
  libmujoco-dev libqhull-dev          # MuJoCo 2.2.2 (its CMake config needs qhull headers)
  libosmesa6-dev liblodepng-dev       # offscreen rendering, PNG frames
  libeigen3-dev liburdfdom-dev libtinyxml2-dev  # linear algebra, URDF parsing, MJCF editing
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libspdlog-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  ffmpeg gnuplot-nox                  # video, plots
  libglfw3-dev xvfb xdotool           # teleassist live: the window (GLFW), its tests (Xvfb + xdotool)
  libspnav-dev                        # teleassist live: a 3D mouse (optional; needs spacenavd to run)
  slurm-wlm munge                     # tests/slurm: a single-node Slurm for scripts/slurm/
  clang libclang-rt-14-dev            # scripts/fuzz.sh, preset fuzz: libFuzzer under ASan + UBSan
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages already installed" >&2
  exit 0
fi

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null 2>&1 || { echo "setup: not root and no sudo; install: ${missing[*]}" >&2; exit 1; }
  sudo_cmd=(sudo)
fi
echo "setup: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
echo "setup: done" >&2
