# The Robotiq 2F-85 reduced to boxes, in the flange frame tool0 (z out of the flange, the
# fingers closing along y): a palm on the flange and two fingers from the palm to just past
# the tool centre point. Used by the planner's collision checks and the simulated gripper.
# Our simplified model, sized to approximate a 2F-85 (85 mm stroke, TCP about 0.15 m out of
# the flange, pads about 2 cm long); no third-party geometry.
palm_size: [0.06, 0.09, 0.075]   # across (x), along the closing direction (y), out of the flange (z)
finger_size: [0.022, 0.012]      # finger and pad width (x) and thickness (y)
fingertip_past_tcp: 0.01         # the pads are about 2 cm long, centred on the TCP
finger_mass: 0.1                 # kg each; much lighter fingers (50 g) let rapier's solver slip a 4 kg object held at 100 N
pad_friction: 1.0
