# Shared by scripts/demo and scripts/test: install what is missing, then build.
# Sourced, not run.

GYROCAL_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
GYROCAL_BUILD="${GYROCAL_BUILD:-$GYROCAL_ROOT/build}"

# Debian packages the build and tests need. Keep in step with README.md.
GYROCAL_PACKAGES=(
  cmake g++ make
  libceres-dev libeigen3-dev
  libboost-program-options-dev
  libyaml-cpp-dev nlohmann-json3-dev libfast-float-dev libssl-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  gnuplot-nox chromium python3-jsonschema python3-yaml time
  pybind11-dev python3-pybind11 python3-dev python3-numpy python3-pytest python3-pandas python3-matplotlib
  libsqlite3-dev libpqxx-dev postgresql python3-dask python3-distributed
)

gyrocal_install() {
  local missing=()
  for p in "${GYROCAL_PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "gyrocal: installing ${missing[*]}" >&2
  local sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq >/dev/null
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
}

gyrocal_build() {
  local build_type="${1:-Release}"
  cmake -S "$GYROCAL_ROOT" -B "$GYROCAL_BUILD" -DCMAKE_BUILD_TYPE="$build_type" -DGYROCAL_BUILD_BENCH=ON >/dev/null
  cmake --build "$GYROCAL_BUILD" -j2 -- --no-print-directory
}
