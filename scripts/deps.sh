# Sourced by scripts/demo and scripts/test: installs, from Debian's packages,
# whatever of the build's dependencies is missing, then configures and builds.
set -euo pipefail

CONTACTID_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
CONTACTID_BUILD="${CONTACTID_BUILD:-$CONTACTID_ROOT/build}"

# Why each package is here: docs/dependencies.md.
CONTACTID_PACKAGES=(
  build-essential cmake pkg-config
  libeigen3-dev libceres-dev
  libboost-dev libboost-program-options-dev
  libyaml-cpp-dev nlohmann-json3-dev
  liborocos-kdl-dev liburdfdom-dev libkdl-parser-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  clang libclang-rt-14-dev
  python3 python3-matplotlib python3-yaml
)

contactid_install_missing() {
  local missing=()
  for p in "${CONTACTID_PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    echo "installing: ${missing[*]}"
    local sudo=""
    [ "$(id -u)" -eq 0 ] || sudo="sudo"
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
  fi
}

contactid_build() {
  cmake -S "$CONTACTID_ROOT" -B "$CONTACTID_BUILD" -DCMAKE_BUILD_TYPE=Release "$@"
  cmake --build "$CONTACTID_BUILD" -j"$(nproc)"
}
