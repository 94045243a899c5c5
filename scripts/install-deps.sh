#!/usr/bin/env bash
# Installs the Debian packages lucerna needs to build, test and run, when they are missing.
# Usage: scripts/install-deps.sh            (build + run + test packages)
# Idempotent: checks each package with `dpkg -s` first and does nothing when all are present.
set -euo pipefail

packages=(
  # Vulkan: the loader, Mesa's lavapipe (software Vulkan) and the Khronos validation layer.
  libvulkan1 mesa-vulkan-drivers vulkan-validationlayers
  # Shader compiler: shaderc + the static glslang / SPIRV-Tools archives build.rs links.
  libshaderc-dev glslang-dev spirv-tools
  # Windowed runs under X11, and the headless X server the tests start.
  xvfb xauth libxkbcommon-x11-0 libxcursor1 libxi6 libxrandr2 libx11-xcb1
  # The OpenGL backend (feature opengl): EGL (glvnd + Mesa's EGL) and Mesa's GL drivers (llvmpipe).
  libegl1 libegl-mesa0 libgl1-mesa-dri
)

missing=()
for p in "${packages[@]}"; do
  dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "lucerna: installing missing Debian packages: ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then
    sudo apt-get update && sudo DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${missing[@]}"
  else
    echo "lucerna: not root; run: apt-get update && apt-get install -y --no-install-recommends ${missing[*]}" >&2
    exit 1
  fi
else
  apt-get update
  DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${missing[@]}"
fi
