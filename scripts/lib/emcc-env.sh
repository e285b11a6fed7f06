# Sourced by scripts/build-core emcc and scripts/web: emscripten's environment and the include
# folder that holds only the header-only dependencies (emcc must not see all of /usr/include).
# Sets NODE_PATH and gyrochain_deps (the folder, absolute). Needs $root (the source tree).
# emscripten's JS optimizer is a node script that needs Debian's acorn.
export NODE_PATH=/usr/share/nodejs
gyrochain_deps="$root/build-web/deps/include"
mkdir -p "$gyrochain_deps"
for d in eigen3 boost nlohmann fmt; do ln -sfn "/usr/include/$d" "$gyrochain_deps/$d"; done
ln -sfn "$(ls -d /usr/include/dragonbox-*/dragonbox | head -n 1)" "$gyrochain_deps/dragonbox"
