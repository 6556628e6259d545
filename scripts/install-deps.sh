#!/usr/bin/env bash
# Installs, with apt-get, whichever of sdlc's Debian packages are missing.
# Idempotent: a no-op when all are present. `--fuzz` adds clang for libFuzzer;
# `--browser` adds Chromium and Node.js for the HTML report's browser test
# (tests/browser/, whose npm packages `npm ci --prefix tests/browser` installs).
set -euo pipefail
pkgs=(cmake make g++ python3 libboost-dev libfmt-dev catch2 libcli11-dev libbenchmark-dev libdcmtk-dev nlohmann-json3-dev
      parallel python3-dev python3-pybind11 python3-numpy python3-pytest)
for arg in "$@"; do
  case "$arg" in
    --fuzz) pkgs+=(clang libclang-rt-14-dev) ;;
    --browser)  # npm comes with nodejs where that is NodeSource's build
      pkgs+=(chromium nodejs)
      command -v npm >/dev/null || pkgs+=(npm) ;;
    *) echo "install-deps.sh: unknown option $arg" >&2; exit 2 ;;
  esac
done
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "install-deps.sh: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if ! command -v sudo >/dev/null; then
    echo "install-deps.sh: not root and no sudo; as root, run: apt-get install ${missing[*]}" >&2
    exit 1
  fi
  SUDO="sudo"
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
