#!/usr/bin/env bash
# cpack -G DEB of the build: one package per component (cdds-runtime, cdds-tools, cdds-ros when
# the nodes are built), each with the project's version and the dependencies its files link
# (dpkg-deb --field), resolvable by apt here (apt-get --simulate install ./...deb); the runtime
# package unpacked into a scratch root (dpkg -x) is what a downstream project (consumer/) builds
# against, with find_package(cdds) and with pkg-config, and runs.
source "$(dirname "$0")/install_lib.sh"

expect_rc "cpack" 0 cpack -G DEB --config "$build/CPackConfig.cmake" -B "$work/pkg"
arch=$(dpkg --print-architecture)
components="runtime tools"
[ "${CDDS_WITH_ROS:-OFF}" != ON ] || components="$components ros"
for c in $components; do
  deb=$work/pkg/cdds-${c}_${version}_$arch.deb
  [ -f "$deb" ] || fail "no $deb (cpack made: $(ls "$work/pkg"))"
  expect_eq "cdds-$c: Package" "cdds-$c" "$(dpkg-deb --field "$deb" Package)"
  expect_eq "cdds-$c: Version" "$version" "$(dpkg-deb --field "$deb" Version)"
  expect_eq "cdds-$c: Architecture" "$arch" "$(dpkg-deb --field "$deb" Architecture)"
  dpkg-deb --info "$deb" > "$work/$c.info"
  echo "cdds-$c: $(dpkg-deb --field "$deb" Depends)"
done
depends() { dpkg-deb --field "$work/pkg/cdds-${1}_${version}_$arch.deb" Depends | tr ',' '\n' | sed 's/^ *//'; }
# has_dep COMPONENT REGEX: a dependency of cdds-COMPONENT names a package matching ^REGEX.
has_dep() {
  depends "$1" | grep -E "^$2" > /dev/null || fail "cdds-$1 does not depend on /^$2/: $(depends "$1" | tr '\n' ',')"
}
# Every library an ELF file of a package needs comes from a package its Depends name (or from
# itself), as dpkg here says: the dependencies are those of the files, not a list kept by hand.
for c in $components; do
  dpkg -x "$work/pkg/cdds-${c}_${version}_$arch.deb" "$work/x-$c"
  names=$(depends "$c" | tr '|' '\n' | sed 's/^ *//; s/ .*//')
  while IFS= read -r f; do
    objdump -p "$f" > /dev/null 2>&1 || continue
    for so in $(objdump -p "$f" | awk '$1 == "NEEDED" { print $2 }'); do
      [ -z "$(find "$work/x-$c" -name "$so")" ] || continue
      path=$(ldconfig -p | awk -v so="$so" '$1 == so && /x86-64/ && !n++ { print $NF }')
      [ -n "$path" ] || fail "cdds-$c: $f needs $so, which ldconfig does not know"
      pkg=$(dpkg -S "$path" 2> /dev/null || dpkg -S "$(realpath "$path")" 2> /dev/null || true)
      pkg=${pkg%%:*}
      [ -n "$pkg" ] || fail "cdds-$c: no package holds $path ($so, needed by $f)"
      printf '%s\n' "$names" | grep -x > /dev/null "$pkg" ||
        fail "cdds-$c: ${f#"$work/x-$c"} needs $so of $pkg, not in Depends: $(depends "$c" | tr '\n' ',')"
    done
  done < <(find "$work/x-$c" -type f -perm -u+x -o -type f -name '*.so*')
done
has_dep runtime libhdf5-
has_dep runtime libstdc\\+\\+6
for p in libhdf5- libyaml-cpp libbox2d libgomp1 libsdl2; do has_dep tools "$p"; done
if [ "${CDDS_WITH_ROS:-OFF}" = ON ]; then
  for p in libroscpp libtf2-ros libyaml-cpp libbox2d libhdf5-; do
    has_dep ros "$p"
  done
  expect_match "cdds-ros needs cdds-tools (the shipped policy, the worlds)" \
    "^cdds-tools \(= $version\)$" "$(depends ros | grep '^cdds-tools')"
fi
# The runtime's shared library: its shlibs, and ldconfig run on install.
dpkg-deb --ctrl-tarfile "$work/pkg/cdds-runtime_${version}_$arch.deb" | tar -x -C "$work" ./shlibs ||
  fail "cdds-runtime has no shlibs file"
expect_match "cdds-runtime's shlibs" "^libcdds_policy $(echo "$version" | cut -d. -f1,2) cdds-runtime" \
  "$(cat "$work/shlibs")"
# What each package holds.
contents() { dpkg-deb --contents "$work/pkg/cdds-${1}_${version}_$arch.deb" | awk '{ print $6 }'; }
expect_match "cdds-runtime: the library" "^\./usr/lib/.*libcdds_policy\.so\.$version$" "$(contents runtime)"
contents runtime | grep -Eq '^\./usr/(bin/cdds$|share/cdds/)' && fail "cdds-runtime holds the tools"
expect_match "cdds-tools: cdds" "^\./usr/bin/cdds$" "$(contents tools)"
expect_match "cdds-tools: the policy" "^\./usr/share/cdds/policies/cdds_default\.h5$" "$(contents tools)"
if [ "${CDDS_WITH_ROS:-OFF}" = ON ]; then
  expect_match "cdds-ros: the assist node" "^\./usr/lib/cdds/cdds_assist_node$" "$(contents ros)"
  expect_match "cdds-ros: package.xml" "^\./usr/share/cdds/package\.xml$" "$(contents ros)"
fi
# apt could install them here (every dependency resolvable; nothing is installed).
debs=()
for c in $components; do debs+=("$work/pkg/cdds-${c}_${version}_$arch.deb"); done
expect_rc "apt-get --simulate install" 0 apt-get --simulate -o Debug::NoLocking=1 \
  --no-install-recommends install "${debs[@]}"
for c in $components; do
  expect_match "apt would install cdds-$c" "^Inst cdds-$c " "$(cat "$work/out")"
done

# --- the runtime package in a scratch root ---------------------------------------------------
root=$work/root
dpkg -x "$work/pkg/cdds-runtime_${version}_$arch.deb" "$root"
policy=$repo/policies/cdds_default.h5
"$build/cdds_c_example" "$policy" | head -n 20 > "$work/ref_c.txt"
cp -r "$repo/tests/install/consumer" "$work/consumer"
expect_rc "consumer: configure against the unpacked package" 0 cmake -S "$work/consumer" \
  -B "$work/cb" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$root/usr" \
  -DCDDS_WANTED_VERSION="$version" -DCMAKE_FIND_PACKAGE_NO_PACKAGE_REGISTRY=ON
expect_match "consumer: the package's cdds" "cdds $version from $root/usr/lib/" "$(cat "$work/out")"
expect_rc "consumer: build" 0 cmake --build "$work/cb"
for p in consumer_c consumer_c_static; do
  expect_rc "$p" 0 "$work/cb/$p" "$policy"
  cmp -s "$work/out" "$work/ref_c.txt" || fail "$p's commands differ from cdds_c_example's"
done
expect_match "consumer_c runs the package's library" "=> $root/usr/lib/.*libcdds_policy\.so\." \
  "$(ldd "$work/cb/consumer_c" | grep libcdds_policy)"
pc_dir=$(dirname "$(find "$root" -name cdds_policy.pc)")
# shellcheck disable=SC2046
cc -o "$work/pc_c" "$work/consumer/consumer.c" $(PKG_CONFIG_PATH=$pc_dir pkg-config --cflags --libs cdds_policy) -lm ||
  fail "pkg-config: the C consumer does not build against the unpacked package"
expect_rc "pkg-config consumer_c" 0 env LD_LIBRARY_PATH="$(dirname "$pc_dir")" "$work/pc_c" "$policy"
cmp -s "$work/out" "$work/ref_c.txt" || fail "the pkg-config consumer's commands differ"
expect_rc "the package's cdds_resave" 0 env LD_LIBRARY_PATH="$(dirname "$pc_dir")" \
  "$root/usr/bin/cdds_resave" "$policy" "$work/resaved.h5"
echo "install_deb_test: ok"
