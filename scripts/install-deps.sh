#!/usr/bin/env bash
# Install hrimpact's build and runtime dependencies from Debian's packages.
# Idempotent: only packages that are missing are installed. Needs root (or sudo).
set -euo pipefail

pkgs=(
  cmake ninja-build g++ make pkg-config
  libgtest-dev libgmock-dev libbenchmark-dev  # tests, benchmarks
  libboost-dev                                # Boost.UUID (FMU GUIDs), Boost.Odeint (dopri5 test)
  libnlopt-cxx-dev                            # bounded / global optimizers
  libcli11-dev libtomlplusplus-dev nlohmann-json3-dev libfmt-dev
  libeigen3-dev                               # small linear algebra (identifiability)
  liburdfdom-dev liborocos-kdl-dev            # robots: URDF parser, kinematics and dynamics
  gnuplot-nox                                 # figures (SVG + PNG via pngcairo)
  clang libclang-rt-14-dev                    # fuzzers, sanitizers
  clang-format                                # source shape check (scripts/lint.py)
  libopenmpi-dev openmpi-bin                  # sweep over MPI ranks (docs/cluster.md)
  pybind11-dev python3-dev python3-numpy      # the Python module (for /usr/bin/python3)
  python3-venv python3-setuptools python3-wheel python3-pip  # its offline venv install
  python3-pytest python3-pandas python3-matplotlib  # its tests and example notebook
  jupyter-nbconvert python3-ipykernel         # the notebook, executed in the tests
  emscripten chromium                         # the browser viewer (WebAssembly, its test)
  unzip libxml2-utils                         # FMU tests: unpack the archive, xmllint
)

# Node.js + npm (the viewer's bundler and browser test): Debian's, unless a node with
# npm is already installed some other way.
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then pkgs+=(nodejs npm); fi

missing=()
for p in "${pkgs[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install-deps: installing ${missing[*]}" >&2
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
