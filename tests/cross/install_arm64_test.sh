#!/usr/bin/env bash
# The arm64 runtime package (docs/arm64.md, "Package"): cpack -G DEB in the cross build makes
# cdds-runtime_<version>_arm64.deb; every library its aarch64 files need is a package of its
# Depends (by the soname's package on this machine, the same name on arm64), and no symbol
# version they need is newer than the libc6 and libstdc++6 it names; unpacked into a scratch
# root (dpkg -x), it is what tests/install/consumer cross-builds against (find_package(cdds)),
# and the consumer's commands under qemu-aarch64 are within 1e-5 of the x86-64 cdds_c_example's.
# Usage: install_arm64_test.sh SOURCE_DIR ARM64_BUILD_DIR X86_BUILD_DIR VERSION
set -euo pipefail
src=$1 arm=$2 x86=$3 version=$4
sysroot=$("$src/tools/arm64_sysroot.sh" --path)
work=$(mktemp -d "${TMPDIR:-/tmp}/cdds_install_arm64.XXXXXX")
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

cpack -G DEB --config "$arm/CPackConfig.cmake" -B "$work/pkg" > "$work/cpack.log" 2>&1 ||
  fail "cpack: $(cat "$work/cpack.log")"
deb=$work/pkg/cdds-runtime_${version}_arm64.deb
[ -f "$deb" ] || fail "no $deb: $(ls "$work/pkg")"
[ "$(dpkg-deb --field "$deb" Architecture)" = arm64 ] || fail "Architecture $(dpkg-deb --field "$deb" Architecture)"
[ "$(dpkg-deb --field "$deb" Version)" = "$version" ] || fail "Version $(dpkg-deb --field "$deb" Version)"
depends=$(dpkg-deb --field "$deb" Depends)
echo "cdds-runtime (arm64): Depends: $depends"
names=$(echo "$depends" | tr ',|' '\n\n' | sed 's/^ *//; s/ .*//')
root=$work/root
dpkg -x "$deb" "$root"
elves=$(find "$root" -type f \( -perm -u+x -o -name '*.so*' \) -exec sh -c \
  'file -b "$1" | grep -q "ARM aarch64" && echo "$1"' _ {} \;)
[ "$(echo "$elves" | wc -w)" -ge 3 ] || fail "aarch64 files in the package: $elves"
for f in $elves; do
  for so in $(aarch64-linux-gnu-objdump -p "$f" | awk '$1 == "NEEDED" { print $2 }'); do
    [ -z "$(find "$root" -name "$so")" ] || continue
    path=$(ldconfig -p | awk -v so="$so" '$1 == so && /x86-64/ && !n++ { print $NF }')
    pkg=$(dpkg -S "$path" 2> /dev/null || dpkg -S "$(realpath "$path")" 2> /dev/null || true)
    pkg=${pkg%%:*}
    [ -n "$pkg" ] || fail "${f#"$root"} needs $so: no package of it here"
    echo "$names" | grep -x > /dev/null "$pkg" || fail "${f#"$root"} needs $so ($pkg), not in Depends: $depends"
  done
done
# The newest symbol versions needed against the versions Depends names.
newest() {  # newest PREFIX: the highest PREFIX<version> any file needs
  for f in $elves; do aarch64-linux-gnu-objdump -T "$f"; done |
    grep -o "$1[0-9.]*" | sed "s/^$1//" | sort -V | tail -n 1
}
glibc=$(newest GLIBC_) glibcxx=$(newest GLIBCXX_)
libc_min=$(echo "$depends" | sed -n 's/.*libc6 (>= \([0-9.]*\)).*/\1/p')
stdcxx_min=$(echo "$depends" | sed -n 's/.*libstdc++6 (>= \([0-9.]*\)).*/\1/p')
[ -n "$libc_min" ] && [ -n "$stdcxx_min" ] || fail "no versioned libc6 and libstdc++6 in $depends"
[ "$(printf '%s\n%s\n' "$glibc" "$libc_min" | sort -V | tail -n 1)" = "$libc_min" ] ||
  fail "the files need GLIBC_$glibc, Depends names libc6 (>= $libc_min)"
# The GCC whose libstdc++ first defines that GLIBCXX_ version.
case $glibcxx in
  3.4.2[0-8] | 3.4.1* | 3.4.[0-9] | "") gcc=10 ;;
  3.4.29) gcc=11 ;; 3.4.30) gcc=12 ;; 3.4.31) gcc=13 ;; 3.4.32) gcc=14 ;;
  *) fail "GLIBCXX_$glibcxx: which GCC?" ;;
esac
[ "$gcc" -le "${stdcxx_min%%.*}" ] ||
  fail "the files need GLIBCXX_$glibcxx (GCC $gcc), Depends names libstdc++6 (>= $stdcxx_min)"
echo "newest symbol versions needed: GLIBC_$glibc, GLIBCXX_$glibcxx"

# A downstream project cross-built against the unpacked package, run under qemu.
cmake -S "$src/tests/install/consumer" -B "$work/cb" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_TOOLCHAIN_FILE="$src/cmake/aarch64-linux-gnu.cmake" -DCDDS_ARM64_SYSROOT="$sysroot" \
  -DCMAKE_PREFIX_PATH="$root/usr" -DCDDS_WANTED_VERSION="$version" \
  -DCMAKE_FIND_PACKAGE_NO_PACKAGE_REGISTRY=ON > "$work/configure.log" 2>&1 ||
  fail "configuring the consumer: $(cat "$work/configure.log")"
grep -q "cdds $version from $root/usr/" "$work/configure.log" ||
  fail "the consumer did not find the package's cdds: $(grep cdds_consumer "$work/configure.log")"
cmake --build "$work/cb" > "$work/build.log" 2>&1 || fail "building the consumer: $(cat "$work/build.log")"
policy=$src/policies/cdds_default.h5
"$x86/cdds_c_example" "$policy" | head -n 20 > "$work/x86.txt"
for p in consumer_c consumer_c_static; do
  file -b "$work/cb/$p" | grep "ARM aarch64" > /dev/null || fail "$p is not aarch64: $(file -b "$work/cb/$p")"
  qemu-aarch64 -L "$sysroot" "$work/cb/$p" "$policy" > "$work/$p.txt" ||
    fail "$p under qemu-aarch64 failed"
  paste -d' ' "$work/$p.txt" "$work/x86.txt" | awk -v p="$p" '
    NF != 4 { print p ": line " NR ": " $0; bad = 1; next }
    { for (i = 1; i <= 2; i++) { d = $i - $(i + 2); if (d < 0) d = -d; if (d > 1e-5) { print p ": line " NR ": " $0; bad = 1 } } }
    END { if (NR != 20) { print p ": " NR " lines"; bad = 1 } exit bad }' || fail "$p's commands differ from x86-64's"
done
echo "install_arm64_test: ok ($(basename "$deb"), consumer_c and consumer_c_static under qemu-aarch64)"
