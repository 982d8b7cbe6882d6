#!/bin/sh
# Install the standalone ykq build (dist/ykq from `python installers/build.py`) for one user,
# or under a prefix:
#
#   installers/linux/install.sh [PREFIX]          # default PREFIX: ~/.local
#   installers/linux/install.sh --uninstall [PREFIX]
#
#   PREFIX/opt/ykq/                                the built folder (replaced if present)
#   PREFIX/bin/ykq -> PREFIX/opt/ykq/ykq           symlink
#   PREFIX/share/applications/ykq.desktop          menu entry (Exec is the absolute link path)
#   PREFIX/share/icons/hicolor/NxN/apps/ykq.png    icons, and scalable/apps/ykq.svg
#
# The built folder is YKQ_DIST if set, else dist/ykq of this checkout.
set -eu

here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
uninstall=0
if [ "${1:-}" = "--uninstall" ]; then uninstall=1; shift; fi
if [ "${1:-}" = "-h" ] || [ "${1:-}" = "--help" ]; then sed -n '2,13p' "$0"; exit 0; fi
prefix=${1:-"$HOME/.local"}
dist=${YKQ_DIST:-"$root/dist/ykq"}
sizes="16 32 48 64 128 256 512"

app="$prefix/opt/ykq"
bin="$prefix/bin"
apps="$prefix/share/applications"
icons="$prefix/share/icons/hicolor"

refresh() {
  command -v update-desktop-database >/dev/null 2>&1 && update-desktop-database -q "$apps" 2>/dev/null || true
  command -v gtk-update-icon-cache >/dev/null 2>&1 && gtk-update-icon-cache -q -t "$icons" 2>/dev/null || true
}

if [ "$uninstall" = 1 ]; then
  rm -rf "$app"
  [ -L "$bin/ykq" ] && rm -f "$bin/ykq"
  rm -f "$apps/ykq.desktop" "$icons/scalable/apps/ykq.svg"
  for n in $sizes; do rm -f "$icons/${n}x${n}/apps/ykq.png"; done
  refresh
  echo "ykq removed from $prefix"
  exit 0
fi

if [ ! -x "$dist/ykq" ]; then
  echo "install.sh: no built app at $dist (run: python installers/build.py)" >&2
  exit 1
fi

# Icons: the checkout's resources/, else the copy bundled in the built folder.
res="$root/resources"
[ -f "$res/ykq.svg" ] || res="$dist/_internal/ykq_gui/resources"

mkdir -p "$prefix/opt" "$bin" "$apps" "$icons/scalable/apps"
rm -rf "$app.new"
cp -a "$dist" "$app.new"
rm -rf "$app"
mv "$app.new" "$app"
ln -sfn "$app/ykq" "$bin/ykq"

sed -e "s|^Exec=ykq |Exec=$bin/ykq |" -e "s|^TryExec=ykq\$|TryExec=$bin/ykq|" \
    "$here/ykq.desktop" > "$apps/ykq.desktop"
chmod 644 "$apps/ykq.desktop"

for n in $sizes; do
  if [ -f "$res/ykq-$n.png" ]; then
    mkdir -p "$icons/${n}x${n}/apps"
    cp "$res/ykq-$n.png" "$icons/${n}x${n}/apps/ykq.png"
  fi
done
[ -f "$res/ykq.svg" ] && cp "$res/ykq.svg" "$icons/scalable/apps/ykq.svg"
refresh

echo "ykq installed in $app; run: $bin/ykq (self-test: $bin/ykq --self-test)"
case ":$PATH:" in *":$bin:"*) ;; *) echo "note: $bin is not on PATH" ;; esac
