# GraNet sizes, CPU-sized default (GraNetConfig; `GraNetConfig::paper()` holds the paper's).
# Chosen so that a forward pass fits the 150 ms budget (docs/performance.md) on 2 cores and training
# fits this machine. Label-sized outputs (views, angles, value classes) and the gripper's
# crop geometry stay as in the paper, so the labels and the evaluation are unchanged.

points: 4096          # paper 12000: the scene graph's cost is linear in points
k: 16                 # paper 32: the sparse hops and every EdgeConv's cost is linear in k
hops: 4               # as the paper
gfe_nodes: 2048       # paper 7000
object_nodes: 1024    # paper 2048
grasp_nodes: 256      # paper 512
views: 300            # as the paper: the view labels are 300 views
angles: 12            # as the paper: the labels' 12 in-plane angles
value_classes: 10     # as the paper: the DoV classes
grasp_points: value   # value: GraNet's learned selection; fps: the paper's "without GPS" ablation
dropout: 0.2

crop:
  samples: 64         # as the paper; 32 would halve the crop MLP's cost
  radius: 0.05        # gripper geometry, as graspnet-baseline
  behind: 0.02
  depths: [0.01, 0.02, 0.03, 0.04]   # the labels' 4 depths

# Hidden widths halved from the paper's (docs/granet.md); only these are free choices.
widths:
  hop_hidden: 16      # paper 32
  hop: 32             # paper 64 (H_local, h_global, H_pos: H is 96 wide, paper 192)
  position: [16, 32]  # paper [32, 64]
  features: 128       # paper 256
  objectness: [64, 32, 8]     # paper [128, 64, 16]
  value: [32, 16]             # paper [64, 32]
  gpg: [256, 512, 256]        # paper [512, 1024, 512]
  approach: 128               # paper 256
  crop: [32, 64, 128]         # paper [64, 128, 256]
  operation: [64, 64]         # paper [128, 128]

# The learning signal (docs/granet.md, 'Learning signal'): the paper's, but the value classes from
# object quantiles and the score over the whole grid, which the ablations kept (docs/granet.md,
# 'Ablations'). Free choices of training, not sizes: a model folder's config.json records them
# when they differ.
training:
  view_targets: paper         # paper: the view scores as labelled; normalised: each row / its maximum, empty rows left out
  value_classes_from: object_quantiles  # paper: the dataset's DoV (even bins per scene); object_quantiles: recomputed from the values
  score_targets: whole_grid   # paper: the score at each depth's positive best angle only; whole_grid: every angle and depth of the labelled view
approach:
  max_tilt_deg: null          # null: every view (the paper); e.g. 90.0: approaches within 90 deg of straight down only
# Decoding (inference only; docs/granet.md, 'Decoding'): the paper's grasp per grasp point, then
# the other angles by score, each at the best-scoring of `depths`; the opening is the predicted
# contact width x width_margin; `score: levels` multiplies each grasp's score by its point's
# view score and value. All four were chosen on scenes/validation.yaml (the paper's: 1, 1.2,
# every depth, operation).
decode:
  grasps_per_point: 12        # 1..=angles
  width_margin: 1.3           # 1..=2
  depths: [0.02, 0.03]        # some of crop.depths; null: every one
  score: levels               # operation: the operation head's score alone; levels: x view score x value
  # refine: { range_deg: 15.0, centre: true }  # turn / centre on the cloud; off: docs/granet.md
