#!/usr/bin/env bash
# Installs the Debian 12 packages handflow needs, only those that are missing (as root, or with
# sudo). Safe to run again.
set -euo pipefail

packages=(
  cmake g++ make pkg-config ccache git ca-certificates
  libopencv-dev libopencv-contrib-dev libtbb-dev libyaml-cpp-dev libspdlog-dev libcli11-dev libeigen3-dev nlohmann-json3-dev
  libgtest-dev libbenchmark-dev
  libxnnpack-dev libpthreadpool-dev
  libfreenect-dev libfreenect-bin libfreenect0.5
  cyclonedds-dev cyclonedds-tools  # plugins/dds: Cyclone DDS's C API and idlc
  pybind11-dev python3-dev python3-numpy python3-pytest python3-opencv
  graphviz
  gstreamer1.0-plugins-base  # video_source gst: pipelines (videotestsrc, videoconvert, appsink)
  clang-14 libclang-rt-14-dev  # scripts/fuzz.sh: libFuzzer harnesses (tests/fuzz/)
)
command -v npm >/dev/null 2>&1 || packages+=(npm)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#packages[@]} packages present"
  exit 0
fi
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
echo "install_deps: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
