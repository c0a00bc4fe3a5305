#!/usr/bin/env bash
# Installs exactly the Debian 12 packages aeoss needs to build, test, benchmark and
# chart. Idempotent: installs only what is missing, and runs `apt-get update` only
# when something is missing. Run as root (or with sudo on PATH).
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  clang-format-14                               # the format check (scripts/format.sh)
  libembree-dev                                 # ray-casting cross-check (Embree 3)
  libopenimageio-dev libopenexr-dev             # image files, the EXR tape
  libspng-dev                                   # fast PNG encoding of frames
  zlib1g-dev                                    # tests inflate the truth EXR's zlib streams
  openimageio-tools python3-imath               # OIIO's and Imath's CMake configs reference their files
  libopencv-core-dev libopencv-imgproc-dev      # fast filtering; OIIO's CMake config needs its headers
  libgeographiclib-dev                           # geodesy (FindGeographicLib.cmake)
  libglm-dev libtbb-dev libfmt-dev
  libtomlplusplus-dev libcli11-dev nlohmann-json3-dev
  catch2                                        # tests (v2 on Debian 12)
  libbenchmark-dev                              # bench/
  ffmpeg                                        # aeoss video; tests read frames back through it
  python3-matplotlib                            # charts (run with /usr/bin/python3)
  libgdal-dev gdal-bin proj-data                # DEMs and footprints (src/scene/); tools the tests and
                                                # terrain/valley-town/generate.py run; the EGM96 grid
  libassimp-dev                                 # mesh models from glTF / OBJ files
  clang-14 libfuzzer-14-dev                     # the libFuzzer targets (tests/fuzz/, scripts/fuzz.sh)
  munge slurmctld slurmd slurm-client           # the one-node Slurm of tests/app/slurm_cluster_test.sh
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps: done"
