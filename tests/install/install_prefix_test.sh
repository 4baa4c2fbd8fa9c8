#!/usr/bin/env bash
# cmake --install into a temporary prefix, then what a user of that prefix does, with the
# checkout and the build directory hidden (install_lib.sh, without_checkout): the layout of each
# component; the version everywhere; a downstream project (consumer/) built with
# find_package(cdds) and with pkg-config, whose commands equal the build tree's cdds_policy's
# (cdds_c_example, cdds_replay) for the same inputs and the shipped policy of share/cdds; the
# installed cdds evaluating an installed world; an installed tools script; roslaunch of the
# installed ROS package in lockstep.
source "$(dirname "$0")/install_lib.sh"

prefix=$work/prefix
expect_rc "cmake --install" 0 cmake --install "$build" --prefix "$prefix"
share=$prefix/share/cdds
policy=$share/policies/cdds_default.h5

# --- layout --------------------------------------------------------------------------------
so_version=$(echo "$version" | cut -d. -f1,2)
expect_files "runtime" "$prefix" bin/cdds_replay bin/cdds_resave \
  "$libdir/libcdds_policy.so" "$libdir/libcdds_policy.so.$so_version" \
  "$libdir/libcdds_policy.so.$version" "$libdir/libcdds_policy.a" \
  "$libdir/pkgconfig/cdds_policy.pc" "$libdir/cmake/cdds/cdds-config.cmake" \
  "$libdir/cmake/cdds/cdds-config-version.cmake" "$libdir/cmake/cdds/cdds-targets.cmake" \
  include/cdds/deploy/cdds_policy.h include/cdds/deploy/policy.hpp include/cdds/core/error.hpp
expect_match "SONAME" "SONAME +libcdds_policy\.so\.$so_version$" \
  "$(objdump -p "$prefix/$libdir/libcdds_policy.so" | grep SONAME)"
# Every header of the deployment API, and of nothing else but what it includes.
for h in "$repo"/include/cdds/deploy/*; do
  expect_files "deployment header" "$prefix/include" "cdds/deploy/$(basename "$h")"
done
expect_eq "headers beyond cdds/deploy" "cdds/core/error.hpp" \
  "$(cd "$prefix/include" && find . -type f ! -path './cdds/deploy/*' | sed 's|^\./||' | sort | tr '\n' ' ' | sed 's/ $//')"
for h in $(cd "$prefix/include" && find . -name '*.h*' | sed 's|^\./||'); do
  c++ -std=c++17 -fsyntax-only -x c++ -I "$prefix/include" $(pkg-config --cflags eigen3) - \
    <<< "#include \"$h\"" 2> "$work/err" || fail "$h does not compile alone against the prefix: $(cat "$work/err")"
done
cc -std=c99 -fsyntax-only -x c -I "$prefix/include" - <<< '#include "cdds/deploy/cdds_policy.h"' ||
  fail "cdds_policy.h is not C"
expect_files "tools" "$prefix" bin/cdds "share/cdds/policies/cdds_default.h5" \
  share/cdds/configs/default.yaml share/cdds/worlds/eval/corridor.yaml \
  share/cdds/tools/fault_suite.sh share/cdds/tools/guard_stress.sh share/cdds/tools/sweep.sh \
  share/cdds/tools/sweep/common.sh
# Each component alone: the runtime has nothing of the tools or the nodes.
expect_rc "install runtime" 0 cmake --install "$build" --prefix "$work/rt" --component runtime
[ ! -e "$work/rt/bin/cdds" ] && [ ! -e "$work/rt/share/cdds" ] ||
  fail "the runtime component installs more than the runtime: $(cd "$work/rt" && find . -type f | head)"
expect_files "runtime alone" "$work/rt" bin/cdds_replay "$libdir/libcdds_policy.so"

# --- one version ---------------------------------------------------------------------------
expect_match "cdds --version" "^cdds $version \([0-9a-f]{12}(-dirty)?|unknown\), built with " \
  "$(without_checkout "$prefix/bin/cdds" --version)"
expect_eq "pkg-config --modversion" "$version" \
  "$(PKG_CONFIG_PATH=$prefix/$libdir/pkgconfig pkg-config --modversion cdds_policy)"
expect_match "cdds-config-version.cmake" "set\(PACKAGE_VERSION \"$version\"\)" \
  "$(cat "$prefix/$libdir/cmake/cdds/cdds-config-version.cmake")"
expect_eq "the checkout's package.xml" "<version>$version</version>" \
  "$(grep -o '<version>[^<]*</version>' "$repo/package.xml")"

# --- the installed cdds, without the checkout ------------------------------------------------
expect_rc "installed cdds eval" 0 without_checkout "$prefix/bin/cdds" eval --controllers cdds \
  --policy "$policy" --world "$share/worlds/eval/corridor.yaml" --runs 1 --threads 1 \
  --out "$work/eval" --record-inputs "$work/rec"
expect_match "eval's results" "^cdds,corridor," "$(cat "$work/eval/results.csv")"
recording=$(ls "$work"/rec/*.cddsrec | head -n 1)
[ -s "$recording" ] || fail "no recording in $work/rec"
expect_rc "installed cdds scan" 0 without_checkout "$prefix/bin/cdds" scan \
  --world "$share/worlds/eval/door_open.yaml" --pose 1 1 0
[ "$(wc -l < "$work/out")" -gt 20 ] || fail "cdds scan printed $(wc -l < "$work/out") lines"
# A tools script: it finds PREFIX/bin/cdds and share/cdds's worlds by itself.
expect_rc "installed guard_stress.sh" 0 without_checkout "$share/tools/guard_stress.sh" \
  "$work/stress" "$policy" --runs 1 --val-runs 1 --stress-runs 1
expect_match "guard_stress.sh's table" "^stress,cdds_default," "$(cat "$work/stress/stress.csv")"
expect_files "guard_stress.sh's evaluations" "$work/stress" eval/results.csv val/results.csv \
  stress/results.csv

# --- a downstream project ------------------------------------------------------------------
# The build tree's commands for the same inputs: the reference.
"$build/cdds_c_example" "$policy" | head -n 20 > "$work/ref_c.txt"
"$build/cdds_replay" "$policy" "$recording" "$work/ref.cddsrec"
cp -r "$repo/tests/install/consumer" "$work/consumer"
expect_rc "consumer: configure (find_package)" 0 without_checkout cmake -S "$work/consumer" \
  -B "$work/cb" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" \
  -DCDDS_WANTED_VERSION="$version" -DCMAKE_FIND_PACKAGE_NO_PACKAGE_REGISTRY=ON
expect_match "consumer: the prefix's package" "cdds $version from $prefix/$libdir/cmake/cdds" \
  "$(cat "$work/out")"
expect_rc "consumer: build" 0 without_checkout cmake --build "$work/cb"
for p in consumer_c consumer_c_static; do
  expect_rc "$p" 0 without_checkout "$work/cb/$p" "$policy"
  cmp -s "$work/out" "$work/ref_c.txt" ||
    fail "$p's commands differ from cdds_c_example's: $(diff "$work/out" "$work/ref_c.txt" | head)"
done
expect_match "consumer_c links the shared library" "libcdds_policy\.so\.$so_version" \
  "$(objdump -p "$work/cb/consumer_c" | grep NEEDED)"
expect_rc "consumer_cxx" 0 without_checkout "$work/cb/consumer_cxx" "$policy" "$recording" \
  "$work/cxx.cddsrec"
cmp -s "$work/cxx.cddsrec" "$work/ref.cddsrec" || fail "consumer_cxx's replay differs from cdds_replay's"
expect_rc "installed cdds_replay" 0 without_checkout "$prefix/bin/cdds_replay" "$policy" \
  "$recording" "$work/installed.cddsrec"
cmp -s "$work/installed.cddsrec" "$work/ref.cddsrec" || fail "the installed cdds_replay differs"
# pkg-config, the C and the C++ API against the shared library.
export PKG_CONFIG_PATH=$prefix/$libdir/pkgconfig
# shellcheck disable=SC2046
cc -O2 -o "$work/pc_c" "$work/consumer/consumer.c" $(pkg-config --cflags --libs cdds_policy) -lm ||
  fail "pkg-config: the C consumer does not build"
# shellcheck disable=SC2046
c++ -std=c++17 -O2 -o "$work/pc_cxx" "$work/consumer/consumer.cpp" \
  $(pkg-config --cflags --libs cdds_policy) || fail "pkg-config: the C++ consumer does not build"
expect_rc "pkg-config consumer_c" 0 without_checkout env LD_LIBRARY_PATH="$prefix/$libdir" \
  "$work/pc_c" "$policy"
cmp -s "$work/out" "$work/ref_c.txt" || fail "the pkg-config consumer's commands differ"
expect_rc "pkg-config consumer_cxx" 0 without_checkout env LD_LIBRARY_PATH="$prefix/$libdir" \
  "$work/pc_cxx" "$policy" "$recording" "$work/pc.cddsrec"
cmp -s "$work/pc.cddsrec" "$work/ref.cddsrec" || fail "the pkg-config consumer's replay differs"

# --- the ROS package -----------------------------------------------------------------------
if [ "${CDDS_WITH_ROS:-OFF}" = ON ]; then
  expect_files "ros" "$prefix" lib/cdds/cdds_assist_node lib/cdds/cdds_sim_node \
    share/cdds/package.xml share/cdds/launch/assist.launch share/cdds/launch/sim_assist.launch \
    share/cdds/launch/chair.yaml
  expect_eq "installed package.xml" "<version>$version</version>" \
    "$(grep -o '<version>[^<]*</version>' "$share/package.xml")"
  export ROS_PACKAGE_PATH=$prefix ROS_HOME=$work/ros ROS_LOG_DIR=$work/ros/log ROS_IP=127.0.0.1
  unset ROS_HOSTNAME
  mkdir -p "$ROS_LOG_DIR"
  expect_eq "the package's path (rospkg, as roslaunch finds it)" "$share" \
    "$(without_checkout /usr/bin/python3 -c 'import rospkg; print(rospkg.RosPack().get_path("cdds"))')"
  expect_match "roslaunch's assist node" " $prefix/(lib/cdds|share/cdds/lib)/cdds_assist_node " \
    "$(without_checkout roslaunch --args cdds_assist cdds assist.launch)"
  port=$(/usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
  export ROS_MASTER_URI=http://127.0.0.1:$port
  rosmaster --core -p "$port" > "$work/ros/master.log" 2>&1 &
  started+=($!)
  for _ in $(seq 100); do
    /usr/bin/python3 -c "import socket; socket.create_connection(('127.0.0.1', $port), 0.2)" \
      2> /dev/null && break
    sleep 0.1
  done
  expect_rc "roslaunch cdds sim_assist.launch" 0 without_checkout timeout 150 roslaunch cdds \
    sim_assist.launch world:="$share/worlds/eval/corridor.yaml" user:=twist lockstep:=true \
    real_time_factor:=0 result_file:="$work/corridor.result"
  expect_match "the closed loop's result" "^corridor goal " "$(cat "$work/corridor.result")"
fi
echo "install_prefix_test: ok ($(cd "$prefix" && find . -type f | wc -l) files in $prefix)"
