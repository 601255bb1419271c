# Evaluation set: 30 cluttered piles of 5-10 seen objects (like GraspNet-1Billion's test scenes).
name: seen
description: 30 piles of 5-10 objects from the seen split
generate:
  - { prefix: seen, count: 30, seed: 2000, layout: pile, sample: { split: seen, count: [5, 10] } }
