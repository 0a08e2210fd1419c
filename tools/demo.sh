#!/usr/bin/env bash
# make demo: bake every task into its sample scene, render a Cycles still of each, and draw the figures.
set -euo pipefail
cd "$(dirname "$0")/.."
py=.venv/bin/python
mkdir -p out
tasks=$($py -c 'from active_motion.controllers.tasks import available; print(" ".join(available()))')
declare -A args=([swing]="" [seesaw]="--extension 0.5" [unicycle]="--target-x 5" [juggle]="--pattern cascade")
declare -A frame=([swing]=420 [seesaw]=300 [unicycle]=100 [juggle]=300)
for task in $tasks; do
  echo "== $task"
  # shellcheck disable=SC2086
  $py -m active_motion bake "$task" ${args[$task]} --scene "sample_blends/$task.blend" \
    --out "out/$task.blend" --trace "out/$task.npz"
  $py -m active_motion render "out/$task.blend" --frame "${frame[$task]}" --out "out/$task.png" --samples 32
done
$py tools/plot_fig5.py out/swing.npz out/swing_fig5.png
[[ " $tasks " == *" seesaw "* ]] && $py tools/plot_tasks.py seesaw out/seesaw.npz out/seesaw_plot.png
[[ " $tasks " == *" unicycle "* ]] && $py tools/plot_tasks.py unicycle out/unicycle.npz out/unicycle_fig12.png
if [[ " $tasks " == *" juggle "* ]]; then
  mkdir -p out/fig9
  for p in cascade shower fountain; do
    $py -m active_motion bake juggle --pattern "$p" --seconds 20 --trace "out/fig9/$p.npz"
  done
  $py tools/plot_tasks.py juggle out/fig9 out/juggle_fig9.png
fi
echo "demo: pictures in out/"
