# GraNet's training dataset (issue 14): the 1000 seeded scenes of scenes/train.yaml (800 piles
# of 3-10 and 200 packed bins of 3-8 seen objects), each labelled once and captured from 6
# scanner poses (the configured one and 5 moved by up to 12 degrees and 4 cm): 6000 samples.
#   binpick dataset generate --spec config/dataset-train.yaml --out ../out/dataset-train-6k [--shard I/N]
scene_set: ../scenes/train.yaml   # relative to this file
scenes: 1000
views: 6
seed: 0                           # of the moved scanner poses
