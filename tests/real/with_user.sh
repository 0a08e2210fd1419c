#!/usr/bin/env bash
# with_user.sh USER_DIR CMD...: run CMD inside the chroot with Blender's user files in USER_DIR (a path
# inside the chroot, /work/...), as a fresh Blender installation has them: config, extensions, scripts.
# (`real-blender sh` starts commands with an empty environment.)
set -euo pipefail
export BLENDER_USER_RESOURCES=$1
shift
exec "$@"
