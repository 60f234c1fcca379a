#!/usr/bin/env bash
# The Debian package as the rig's PC gets it (docs/architecture.md, "Installation, packaging and
# versions"): cpack -G DEB into a scratch folder, the package's name and dependencies, dpkg -x into
# a scratch root, the installed file list (front ends, docs, desktop entry, icons, man pages, udev
# rule; no benches, tests or build tools), --version of each front end, a CLI run and a studio
# screenshot from the scratch root with the working folder outside the source and build trees,
# and desktop-file-validate on the installed entry.
#   test_package.sh CPACK BUILD_DIR SOURCE_DIR VERSION
set -euo pipefail
cpack=$1 build=$2 source=$3 version=$4
fail() { echo "FAIL: $*" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"

start=$SECONDS
"$cpack" -G DEB --config "$build/CPackConfig.cmake" -B "$tmp/pack" >"$tmp/cpack.log" 2>&1 ||
  { cat "$tmp/cpack.log"; fail "cpack"; }
arch=$(dpkg --print-architecture)
deb="$tmp/pack/positioner-studio_${version}_${arch}.deb"
[ -f "$deb" ] || { ls "$tmp/pack"; fail "no $(basename "$deb")"; }
echo "packed $(basename "$deb"), $(du -k "$deb" | cut -f1) KiB, in $((SECONDS - start)) s"

depends=$(dpkg-deb -f "$deb" Depends)
echo "Depends: $depends"
for dep in qt6-qpa-plugins libqt6widgets6 libqt6serialport6 libqcustomplot2.1-qt6 libqt6svg6; do
  grep -q "$dep" <<<"$depends" || fail "Depends lacks $dep"
done
[ "$(dpkg-deb -f "$deb" Section)" = science ] || fail "Section is not science"

root="$tmp/root"
dpkg -x "$deb" "$root"
(cd "$root" && find . \( -type f -o -type l \) | sort) >"$tmp/files"
for f in usr/bin/positioner-studio usr/bin/positioner-cli usr/bin/positioner-emulator \
  usr/bin/positioner-docs \
  usr/share/doc/positioner-studio/README.md usr/share/doc/positioner-studio/LICENSE \
  usr/share/doc/positioner-studio/copyright usr/share/doc/positioner-studio/docs/serial-usage.md \
  usr/share/doc/positioner-studio/docs/architecture.md \
  usr/share/applications/positioner-studio.desktop \
  usr/share/icons/hicolor/scalable/apps/positioner-studio.svg \
  usr/share/man/man1/positioner-cli.1.gz usr/share/man/man1/positioner-emulator.1.gz \
  usr/share/man/man1/positioner-studio.1.gz \
  usr/share/positioner-studio/udev/99-positioner-studio.rules \
  usr/share/positioner-studio/elmo/wdog.txt; do
  grep -qx "./$f" "$tmp/files" || fail "not installed: /$f"
done
for size in 16 32 48 64 128 256; do
  png="usr/share/icons/hicolor/${size}x${size}/apps/positioner-studio.png"
  grep -qx "./$png" "$tmp/files" || fail "not installed: /$png"
  file -b "$root/$png" | grep -q "PNG image data, $size x $size" || fail "/$png is not ${size}x${size}"
done
[ "$(ls "$root/usr/bin" | wc -l)" -eq 4 ] || fail "usr/bin holds more than the four front ends: $(ls "$root/usr/bin")"
! grep -E 'bench|eval|/tests?/|icon-tool|\.a$|/lib/udev' "$tmp/files" || fail "benches, tests, tools, libraries or an active udev rule installed"
! grep -l "$source" "$root"/usr/bin/* || fail "an installed binary names the source tree $source"
zcat "$root/usr/share/man/man1/positioner-cli.1.gz" | grep -q 'Show the version' || fail "the CLI's man page lacks --version"
zcat "$root/usr/share/man/man1/positioner-cli.1.gz" | grep -q -- "$build" && fail "the CLI's man page names the build tree"

for program in positioner-studio positioner-cli positioner-emulator positioner-docs; do
  line=$(QT_QPA_PLATFORM=offscreen "$root/usr/bin/$program" --version) || fail "$program --version failed"
  [[ "$line" =~ ^$program\ ${version//./\\.}(\ \(git\ [0-9a-f]+(-dirty)?\))?$ ]] ||
    fail "$program --version printed '$line'"
done
echo "version: $line"

"$root/usr/bin/positioner-cli" run --controller switching --json >"$tmp/run.json" ||
  fail "positioner-cli run --controller switching --json"
python3 - "$tmp/run.json" <<'PY' || fail "positioner-cli run --json: not a document with a runs array"
import json, sys
doc = json.load(open(sys.argv[1]))
assert isinstance(doc.get("runs"), list) and doc["runs"], doc
PY

QT_QPA_PLATFORM=offscreen "$root/usr/bin/positioner-studio" --scenario fig8 \
  --screenshot "$tmp/fig8.png" --no-settings || fail "positioner-studio --scenario fig8 --screenshot"
file -b "$tmp/fig8.png" | grep -q "PNG image data" || fail "the screenshot is not a PNG"
[ "$(stat -c %s "$tmp/fig8.png")" -gt 20000 ] || fail "the screenshot is nearly empty"

desktop-file-validate "$root/usr/share/applications/positioner-studio.desktop" ||
  fail "desktop-file-validate"
echo "ok: package installed into a scratch root and run from there in $((SECONDS - start)) s"
