# Evaluation set: 30 cluttered piles of 5-10 novel objects (like GraspNet-1Billion's test scenes).
name: novel
description: 30 piles of 5-10 objects from the novel split
generate:
  - { prefix: novel, count: 30, seed: 4000, layout: pile, sample: { split: novel, count: [5, 10] } }
