#!/usr/bin/env bash
# Runs the configs whose probe histories a refactoring must keep bitwise equal, with
# the given alula binary, into OUT/<config path>/ (one output directory each).
#   tests/tools/run_reference_set.sh BUILD_DIR OUT [extra alula run arguments]
# Compare two such trees with tests/tools/compare_outputs.py.
set -uo pipefail
build=$1
out=$2
shift 2
here="$(cd "$(dirname "$0")/../.." && pwd)"
configs=(
  mechanisms/double_pendulum mechanisms/driven_spin_up mechanisms/flipping_body
  mechanisms/four_bar mechanisms/pendulum mechanisms/snap_through_truss
  mechanisms/spring_chain_static mechanisms/spring_mass_damper
  sze2004/sze31_8x1 sze2004/sze31_16x1 sze2004/sze31_16x1_gmsh sze2004/sze31_beam8
  sze2004/sze32_8x1 sze2004/sze32_16x1 sze2004/sze32_beam8
  beams/cantilever_eigen beams/cantilever_linear beams/rigid_spin
  eigen/cantilever_8x1 eigen/prestressed_strip_32x1 eigen/beck_column_32x1
  shells/thin_cantilever_8x1 shells/scordelis_lo_roof
  examples/tour examples/mesh_tour
  mav_wing/structure_eigen
  flap_plate/case4_5hz_16x6
)
status=0
for c in "${configs[@]}"; do
  mkdir -p "$out/$c"
  if ! OMP_NUM_THREADS=1 "$build/bin/alula" --log-level warn run "$here/configs/$c.json" -o "$out/$c" \
      "$@" >"$out/$c/stdout.txt" 2>"$out/$c/stderr.txt"; then
    echo "run failed: $c (see $out/$c/stderr.txt)"
    status=1
  fi
done
exit $status
