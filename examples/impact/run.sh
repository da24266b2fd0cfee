#!/usr/bin/env bash
# The main job: pack a suspension, drop the impactor, plot. Output in examples/impact/output/.
#   bash examples/impact/run.sh [build-dir]     (make example does this)
# Environment: N (300), PHI (0.54), MU (1.0), U0 (4.26), AI (2.25), STEPS (2000), NP (1: MPI
# ranks), CONV (physical | authors: the grains' momentum balance), MODEL (consistent |
# authors: the suspension model), SUBSTEPS (fluid steps per 1e-3; unset: in.impact's default, 4 for
# the consistent model, 1 for the authors'), OUT
# (output folder), PRECISION (double | float: the fluid's PDF storage), IMAGE (500: a
# mid-slice PNG every this many steps, paper Fig. 1d; 0: none).
# The paper's N = 2000 run: N=2000 AI=4.5 (hours on 2 cores).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
top=$(cd "$here/../.." && pwd)
build=$(cd "${1:-$top/build}" && pwd)
N=${N:-300} PHI=${PHI:-0.54} MU=${MU:-1.0} U0=${U0:-4.26} AI=${AI:-2.25} STEPS=${STEPS:-2000}
NP=${NP:-1} CONV=${CONV:-physical} MODEL=${MODEL:-consistent} SUBSTEPS=${SUBSTEPS:-}
IMAGE=${IMAGE:-500} PRECISION=${PRECISION:-double}
out=${OUT:-$here/output}
mkdir -p "$out" && cd "$out"
lmp=("$build/plugin/lmp_lbfs")
if [ "$NP" -gt 1 ]; then
  lmp=(mpirun --allow-run-as-root --oversubscribe -np "$NP" "$build/plugin/lmp_lbfs")
fi
pack=pack_N${N}_phi${PHI}.data
if [ ! -f "$pack" ]; then
  echo "== packing N=$N phi=$PHI (stock LAMMPS styles)"
  "$build/plugin/lmp_lbfs" -in "$here/in.pack" -log log.pack -screen none \
    -var N "$N" -var phi "$PHI" -var aI "$AI" -var out "$pack"
fi
name=impact_N${N}_phi${PHI}_mu${MU}_u${U0}
[ "$CONV" = physical ] || name=${name}_$CONV
[ "$MODEL" = consistent ] || name=${name}_$MODEL
subvar=()
[ -z "$SUBSTEPS" ] || { name=${name}_sub$SUBSTEPS; subvar=(-var substeps "$SUBSTEPS"); }
[ "$PRECISION" = double ] || name=${name}_$PRECISION
echo "== impact: N=$N phi=$PHI mu=$MU u0=$U0 u* a_I=$AI, $STEPS steps (thermo below is the progress)"
"${lmp[@]}" -in "$here/in.impact" -log "log.$name" -var lbfs_plugin "$build/plugin/lbfsplugin.so" \
  -var potdir "$top/potentials" -var pack "$pack" -var mu "$MU" -var u0 "$U0" -var aI "$AI" \
  -var steps "$STEPS" -var conv "$CONV" -var model "$MODEL" \
  "${subvar[@]}" -var precision "$PRECISION" -var image "$IMAGE" -var out "$name"
/usr/bin/python3 "$top/tools/plot_impact.py" "$name.dat" --aI "$AI" -o "$name.png" \
  --label "N=$N, phi=$PHI, mu=$MU, u0=$U0 u*, $CONV"
/usr/bin/python3 "$top/tools/plot_persistence.py" --diagram "$name.persistence" \
  --series "${name}_persistence.dat" --t v_t --tp "c_pers[2]" --force v_Fcs \
  -o "${name}_persistence.png" >/dev/null
echo "== results in $out: $name.png (trajectory, forces), ${name}_persistence.png (Fig. 8),"
echo "   $name.dat, ${name}_split.dat (force by part), ${name}_persistence.dat, $name.dump, log.$name"
