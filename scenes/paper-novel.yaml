# The paper's real-robot protocol (GraNet, IROS 2023, Table II): 4 scenes of 3-5 novel objects.
name: paper-novel
description: 4 piles of 3-5 novel (procedural) objects, as in GraNet's real UR5 trials
scenes:
  - { name: novel-a, seed: 1101, layout: pile, sample: { split: novel, count: [3, 3] } }
  - { name: novel-b, seed: 1102, layout: pile, sample: { split: novel, count: [4, 4] } }
  - { name: novel-c, seed: 1103, layout: pile, sample: { split: novel, count: [4, 4] } }
  - { name: novel-d, seed: 1104, layout: pile, sample: { split: novel, count: [5, 5] } }
