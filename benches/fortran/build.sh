#!/bin/sh
# Builds the test-only FORTRAN transcription of McCarty (1978), Appendix B, with gfortran:
# one MADLOT driver executable per material, in two builds:
#   target/fortran/madlot-{cord,warp,fill}: the listing's layout, the driver, F and the helper
#     routines (FSW, RLIM, TBL2) compiled as separate files, so every call is a real call;
#   target/fortran/madlot-{cord,warp,fill}-inline: the same three files as one translation
#     unit (concatenated), so that gfortran may inline FSW, RLIM, TBL2 (and F) where it likes.
#
#   benches/fortran/build.sh [OUTDIR]      (default: target/fortran under the repository)
#
# Flags: -O2 -ffp-contract=off (no fused multiply-add: every product and sum is rounded,
# as the Rust's are), DOUBLE PRECISION throughout in the source. -Werror=conversion-extra
# refuses any implicit conversion, so that no single-precision constant or integer slips in.
# Each executable is written under a temporary name and renamed, so that concurrent builds
# (tests and the bench) never run a half-written file.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
out=${1:-"$root/target/fortran"}
FC=${FC:-gfortran}
if ! command -v "$FC" >/dev/null 2>&1; then
    echo "build.sh: $FC not found: install it with 'apt-get install gfortran'" >&2
    exit 3
fi
FLAGS="-O2 -ffp-contract=off -std=legacy -Wall -Wno-align-commons -Wno-unused-variable -Wconversion-extra -Werror=conversion-extra -Werror=line-truncation"
mkdir -p "$out"
for mat in cord warp fill; do
    tmp="$out/.madlot-$mat.$$"
    "$FC" $FLAGS -o "$tmp" "$here/madlot.f" "$here/f$mat.f" "$here/subs.f"
    mv -f "$tmp" "$out/madlot-$mat"
    cat "$here/madlot.f" "$here/f$mat.f" "$here/subs.f" > "$tmp.f"
    "$FC" $FLAGS -o "$tmp" "$tmp.f"
    rm -f "$tmp.f"
    mv -f "$tmp" "$out/madlot-$mat-inline"
done
"$FC" --version | head -n 1 > "$out/.version.$$"
echo "$FLAGS" >> "$out/.version.$$"
mv -f "$out/.version.$$" "$out/version"
