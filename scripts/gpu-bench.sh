#!/usr/bin/env bash
# Runs the backend benchmark (crates/gpu/examples/bench.rs: CPU scalar, CPU lanes, eval, GPU) and
# the materials' frame rates (`worley bench`: the paper's 512x512 gallery, GPU time where the
# adapter has timestamps) on a Linux machine with a real NVIDIA GPU, from binaries built on
# another machine.
#
#   scripts/gpu-bench.sh build            # on the build machine: a release binary and the Vulkan
#                                         # loader's .deb, both into .gpu-bench/
#   scripts/gpu-bench.sh run [SIZES...]   # on the GPU machine (copy .gpu-bench/ and this script):
#                                         # unpack the loader if the system has none, point Vulkan
#                                         # at the NVIDIA driver, run (default sizes 512 2048 4096)
set -euo pipefail
cd "$(dirname "$0")/.."
dir=.gpu-bench
case "${1:-}" in
  build)
    cargo build --release -p worley-gpu --example bench
    cargo build --release -p worley-cli
    mkdir -p "$dir"
    cp target/release/examples/bench target/release/worley "$dir/"
    # The Vulkan loader, libvulkan.so.1: GPU machines often have the driver but not the loader.
    (cd "$dir" && rm -f libvulkan1_*.deb && apt-get download libvulkan1)
    echo "built $dir/: copy it and scripts/ to the GPU machine, then run: scripts/gpu-bench.sh run"
    ;;
  run)
    shift
    if ! ldconfig -p | grep -q 'libvulkan\.so\.1'; then
      for f in "$dir"/*.deb; do dpkg -x "$f" "$dir/root"; done
      export LD_LIBRARY_PATH="$PWD/$dir/root/usr/lib/x86_64-linux-gnu:${LD_LIBRARY_PATH:-}"
    fi
    for icd in /usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json /usr/share/vulkan/icd.d/nvidia_icd.json \
      /etc/vulkan/icd.d/nvidia_icd.json; do
      if [ -f "$icd" ]; then
        export VK_DRIVER_FILES="$icd"
        break
      fi
    done
    if [ -z "${XDG_RUNTIME_DIR:-}" ]; then
      XDG_RUNTIME_DIR=$(mktemp -d)
      export XDG_RUNTIME_DIR
    fi
    [ $# -gt 0 ] || set -- 512 2048 4096
    "$dir/bench" "$@"
    echo
    "$dir/worley" bench --size 512 --frames 200
    ;;
  *)
    echo "usage: $0 build | run [SIZES...]" >&2
    exit 2
    ;;
esac
