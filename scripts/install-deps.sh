#!/usr/bin/env bash
# Installs the Debian packages formation needs to build, test and run, and
# the browser test's npm packages into tests/browser/node_modules.
# Idempotent: packages already present are left alone; apt-get runs only
# when something is missing, npm ci only when the lock file changed.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libyaml-cpp-dev libcli11-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libcairo2-dev nlohmann-json3-dev libgif-dev libtbb-dev
  ffmpeg
  clang libclang-rt-dev clang-format clang-tidy
  python3 python3-yaml python3-dev pybind11-dev python3-numpy python3-matplotlib
  chromium
)
# The browser test runs on Node (any recent one will do): Debian's nodejs
# and npm only when there is no node and npm on PATH already.
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  packages+=(nodejs npm)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}"
  sudo_cmd=()
  if [ "$(id -u)" -ne 0 ]; then
    sudo_cmd=(sudo)
  fi
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The browser test's npm packages (playwright-core), exactly as locked;
# skipped while node_modules was installed from this very lock file.
browser_dir="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/tests/browser"
stamp="$browser_dir/node_modules/.formation-lock.sha256"
lock_sum="$(sha256sum "$browser_dir/package-lock.json" | cut -d' ' -f1)"
if [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "$lock_sum" ]; then
  echo "install-deps: npm ci in tests/browser"
  npm ci --prefix "$browser_dir" --no-audit --no-fund --loglevel=error
  echo "$lock_sum" > "$stamp"
fi
