# Training generator for binpick's generated shapes (split `shapes`, `assets::shapes`): seeded
# piles and packed bins of primitive assemblies, to widen the geometry GraNet trains on beyond
# the seen YCB objects. No evaluation set holds a shape; seeds are far from every other set's.
name: train-shapes
description: training scenes of 3-10 generated shapes, 80 % piles and 20 % packed
generate:
  - { prefix: shapes-pile, count: 400, seed: 300000, layout: pile, sample: { split: shapes, count: [3, 10] } }
  - { prefix: shapes-packed, count: 100, seed: 400000, layout: packed, sample: { split: shapes, count: [3, 8] } }
