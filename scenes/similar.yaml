# Evaluation set: 30 cluttered piles of 5-10 similar objects (like GraspNet-1Billion's test scenes).
name: similar
description: 30 piles of 5-10 objects from the similar split
generate:
  - { prefix: similar, count: 30, seed: 3000, layout: pile, sample: { split: similar, count: [5, 10] } }
