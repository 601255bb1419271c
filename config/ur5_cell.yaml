# binpick's real cell: a UR5 (CB3) with a Robotiq 2F-85 on its URCap socket and a PhoXi-like
# scanner that saves PLY files. `binpick cell --host HOST --dry-run` checks it without moving
# anything. Every field is required unless marked; base frame as in the cell file.

# The cell's geometry, robot (URDF, TCP, home, joint limits), gripper drive and geometry, the
# grasping and the trial protocol (`trials:`, e.g. max_attempts, avoid_repeated_failures): a cell
# config like sim.yaml (relative to this file). Measure the real bin, table and drop zone and
# give them their own file.
cell: sim.yaml

controller:
  host: null                # optional: the controller's host name or IP address. None is shipped, so
                            # `binpick cell` needs `--host HOST` or your copy of this file to name one
  rtde_port: 30004
  secondary_port: 30002     # the control program is uploaded here
  dashboard_port: 29999
  gripper_port: 63352       # Robotiq URCap socket on the controller
  frequency: 125            # controller cycle, Hz: 125 on a CB3, 500 on an e-Series
  watchdog_s: 0.1           # the control program stops the arm after this long without the PC
  lost_after_periods: 10    # RTDE link lost after this many periods without a package
  power_on: false           # true: power on and release the brakes through the dashboard first

# Checked on every trajectory before it moves (cell::safety): a trajectory that leaves the box or
# is faster than the cap is refused, and nothing is sent. The planner plans at the cap.
safety:
  workspace:                # box the TCP must stay in, base frame, m: bin, drop zone, home and the way between
    min: [-0.85, -0.6, 0.005]
    max: [0.85, 0.8, 1.2]      # the planner's joint moves between bin and drop lift the TCP to ~0.95 m
  max_speed_fraction: 0.25  # of the joint speed limits: first runs; raise once the cell is trusted

gripper:                    # hw::gripper::RobotiqGripperConfig
  speed: 255                # SPE 0..255 (about 20..150 mm/s)
  force: 100                # FOR 0..255 (about 20..235 N)
  opening_at_open: 0.085    # m at POS 0; must match the cell's gripper.stroke
  closed_position: 230      # POS where the pads meet: close on nothing and read POS
  move_timeout_s: 5.0
  activation_timeout_s: 10.0
  reply_timeout_s: 2.0

scanner:                    # hw::scanner::ScannerAdapterConfig
  # A command that captures one frame into the PLY path {out} (replace with your capture tool),
  # or `{ kind: watch, folder: /srv/scans }` for a folder the scanner software saves into.
  source: { kind: command, run: "phoxi-capture --output {out}", timeout_s: 10 }
  unit: millimetres         # PhoXi's; or metres
  scanner_to_base: { xyz: [0.5, 0.0, 1.0], rpy_deg: [180, 0, 0] }   # measured by `binpick cell calibrate`
