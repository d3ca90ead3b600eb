#!/usr/bin/env bash
# Train the shipped demo ERFNet on frames of the synthetic world and export it into the package.
#
# Usage: examples/train_demo_model.sh SIM_ROOT [OUT_DIR]
#   SIM_ROOT: simulated sequences in the RELLIS-3D layout
#             (<seq>/pylon_camera_node/*.jpg, <seq>/pylon_camera_node_label_id/*.png) with
#             train.lst / val.lst / test.lst; where the lists are missing they are written
#             first (whole sequences, or contiguous blocks in time, never random frames).
# The recipe is the paper's (Adam 5e-4, wd 2e-4, batch 2, plateau halving, 640x400, two stages);
# only the epoch count is cut (EPOCHS, default 30 per stage) so that a CPU run ends in hours.
set -euo pipefail
SIM_ROOT=${1:?usage: $0 SIM_ROOT [OUT_DIR]}
OUT_DIR=${2:-runs/demo_erfnet}
EPOCHS=${EPOCHS:-30}
PY=${PYTHON:-python}
MODEL=python/hybridtrav/models/erfnet_sim_640x400.pt

if [ ! -f "$SIM_ROOT/train.lst" ]; then
  "$PY" -c "import sys; from hybridtrav.segmentation.dataset import write_split_lists; print(write_split_lists(sys.argv[1]))" "$SIM_ROOT"
fi
"$PY" -m hybridtrav train "$SIM_ROOT" --out "$OUT_DIR" --model erfnet --stage both \
  --epochs "$EPOCHS" --width 640 --height 400 --batch-size 2 --lr 5e-4 --weight-decay 2e-4
"$PY" -m hybridtrav export-model "$OUT_DIR/decoder/best.pt" "$MODEL"
# mIoU on held-out simulated frames (test split), both conventions, and the forward time.
"$PY" -m hybridtrav evaluate "$MODEL" --data-root "$SIM_ROOT" --split test --json "$OUT_DIR/eval_test.json"
