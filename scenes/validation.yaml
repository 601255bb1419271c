# Validation set: 30 piles of 5-10 seen objects, like `seen.yaml` but from other seeds. Inference
# options (decoding, sizes) are chosen on these scenes, so the 90 evaluation scenes stay a test.
name: validation
description: 30 piles of 5-10 objects from the seen split, for choosing inference options
generate:
  - { prefix: validation, count: 30, seed: 5000, layout: pile, sample: { split: seen, count: [5, 10] } }
