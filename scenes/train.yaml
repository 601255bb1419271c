# Training generator: seeded piles and packed scenes of seen objects. Seeds start far from
# the evaluation sets' so no training scene repeats an evaluation scene.
name: train
description: training scenes of 3-10 seen objects, 80 % piles and 20 % packed
generate:
  - { prefix: train-pile, count: 800, seed: 100000, layout: pile, sample: { split: seen, count: [3, 10] } }
  - { prefix: train-packed, count: 200, seed: 200000, layout: packed, sample: { split: seen, count: [3, 8] } }
