# GraNet's second training set: the 500 seeded scenes of scenes/train-shapes.yaml (400 piles of
# 3-10 and 100 packed bins of 3-8 generated shapes), each labelled once and captured from 6
# scanner poses as in config/dataset-train.yaml: 3000 samples. Trained on beside that set
# (`binpick train --dataset A --dataset B`).
#   binpick annotate --split shapes
#   binpick dataset generate --spec config/dataset-train-shapes.yaml --out ../out/dataset-train-shapes [--shard I/N]
scene_set: ../scenes/train-shapes.yaml   # relative to this file
scenes: 500
views: 6
seed: 0                                  # of the moved scanner poses
