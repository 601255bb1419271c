# binpick cell calibration (issue 15, docs/calibration.md): the target the gripper holds and the
# search and pose parameters. Every field is optional; these are the defaults.

sphere_diameter: 0.04              # m: a matte (not shiny) 40 mm sphere; measure yours with calipers
sphere_offset_guess: [0.0, 0.0, 0.02]   # m, TCP frame: a guess only (the solve finds the offset)
search_radius: 0.08                # m around the expected place: covers a scanner pose off by a few cm / deg
inlier_threshold: 0.0015           # m from the sphere's surface: 3 sigma of a 0.5 mm depth noise
ransac_iterations: 1000
min_inliers: 200                   # a 40 mm sphere at 1 m shows about 1500 points on a PhoXi M
seed: 15

poses:
  count: 12
  tilt_deg: [15, 35]               # tool tilt away from the line to the scanner
  image_margin: 0.3                # fraction of the half image kept free at the border
  range_margin: 0.1                # m inside the scanner's working range
  min_height: 0.25                 # m above the table top for the sphere centre
  min_spacing: 0.05                # m between sphere centres
  speed_scale: 0.25                # of the cell's joint limits (binpick cell calibrate: at most safety.max_speed_fraction)
  max_tries: 4000
