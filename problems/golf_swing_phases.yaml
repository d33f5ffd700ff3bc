# The two-handed planar golf swing of problems/golf_swing.yaml (issue 13) with its backswing:
# phase `back` from address at rest (hub square, left arm and club hanging straight down the
# plane, wrist uncocked) to the top of the backswing at a free time t1, and phase `down` to
# impact at tf, maximising the clubhead speed there (the shipped problem's objective and impact
# conditions: arm and club in line pointing down). Same mechanism, bounds and mesh family.
# The top of the backswing: every segment at rest (as the shipped problem starts), the shaft
# past vertical (angle(club) <= pi/2; the shipped top is pi/4), the pose free. Address: left
# arm and club in line down the plane (3 pi / 2) at rest, the hub turn free (with the hub
# square, 0, the right hand cannot reach the grip). All states continuous at t1.
# Whole swing fixed at tf = 1.2 s: the "Tour Tempo" 3:1 ratio, 27 frames back and 9 down at
# 30 frames/s = 0.9 s + 0.3 s (Novosel & Garrity 2004, Tour Tempo, Doubleday). The split
# between the two is the optimiser's: a longer downswing gains speed (this model has no
# torque-velocity limit, see problems/golf_swing.yaml), a longer backswing a bigger wind-up
# and a faster start into the downswing.
# Known limitation (issue 13 follow-up): the model has no shoulder stop, and the optimum's top
# is not a golfer's: the left arm turns 275 deg back (to angle -0.08 rad, past vertical) and
# the club about 400 deg, the hub on its -1.5 rad bound, the wrist near its -2.2 rad cock.
# A path constraint angle(left_arm) >= pi/2 (arm no further back than straight up) made Ipopt
# stop with step_computation_error (87 iterations, linkage multipliers ~1e18, 150 s).
# The total time is then not binding: H ~ 0 (-4e-6) in both phases, the downswing from rest
# at a free top takes 0.51 s.
# Modelling assumptions (no source): as problems/golf_swing.yaml.
name: golf_swing_phases
source: Winter (2009) Table 4.1; Chiang (2016); Jorgensen (1994) via Bourg (2013); Novosel & Garrity (2004) tempo
parameters:
  H: 1.80
  BM: 80.0
  g: "9.81*sin(60*pi/180)"
  w: 0.15
  La: "(0.186 + 0.146)*H"        # left arm, shoulder to wrist
  ma: "0.050*BM"
  Lu: "0.186*H"                  # right upper arm
  mu: "0.028*BM"
  Lf: "0.146*H"                  # right forearm (elbow to wrist)
  mf: "0.022*BM"                 # forearm + hand
  Lh: "0.108*H"                  # hand
  Lc: 1.10
  m_head: 0.20
  m_shaft: 0.10
  mc: "m_head + m_shaft"
  cc: "(m_shaft*Lc/2 + m_head*Lc)/mc"
  Ic: "m_shaft*(Lc^2/12 + (cc - Lc/2)^2) + m_head*(Lc - cc)^2"
definitions:
  # position of the right hand's grip point along the shaft, from the left wrist
  grip_s: >-
    (pos_x(right_forearm.grip) - pos_x(club.origin))*cos(angle(club))
    + (pos_y(right_forearm.grip) - pos_y(club.origin))*sin(angle(club))
mechanics:
  coordinates: relative
  gravity: [0, "-g"]
  bodies:
    hub: {mass: 10.0, inertia: 1.2, markers: {l_shoulder: [w, 0], r_shoulder: ["-w", 0]}}
    left_arm: {mass: ma, com: ["0.530*La", 0], inertia: "ma*(0.368*La)^2",
               markers: {wrist: [La, 0]}}
    club: {mass: mc, com: [cc, 0], inertia: Ic, markers: {head: [Lc, 0]}}
    right_upper_arm: {mass: mu, com: ["0.436*Lu", 0], inertia: "mu*(0.322*Lu)^2",
                      markers: {elbow: [Lu, 0]}}
    right_forearm: {mass: mf, com: ["0.682*Lf", 0], inertia: "mf*(0.468*Lf)^2",
                    markers: {grip: ["Lf + 0.5*Lh", 0]}}
  joints:
    spine: {type: revolute, parent: ground, child: hub}
    left_shoulder: {type: revolute, parent: hub, child: left_arm, parent_point: l_shoulder}
    wrist: {type: revolute, parent: left_arm, child: club, parent_point: wrist}
    right_shoulder: {type: revolute, parent: hub, child: right_upper_arm, parent_point: r_shoulder}
    right_elbow: {type: revolute, parent: right_upper_arm, child: right_forearm, parent_point: elbow}
    right_grip: {type: point_on_line, parent: club, child: right_forearm, axis: [1, 0],
                 child_point: grip}
  actuators:
    spine: tau_hub
    left_shoulder: tau_ls
    wrist: tau_w
    right_shoulder: tau_rs
    right_elbow: tau_re
states:                 # defaults each phase inherits
  spine: {bounds: [-1.5, 0.6], unit: rad}
  left_shoulder: {unit: rad}
  wrist: {bounds: [-2.2, 0.6], unit: rad}
  right_shoulder: {unit: rad}
  right_elbow: {bounds: [-2.8, 0.0], unit: rad}
  spine_dot: {unit: rad/s}
  left_shoulder_dot: {unit: rad/s}
  wrist_dot: {unit: rad/s}
  right_shoulder_dot: {unit: rad/s}
  right_elbow_dot: {unit: rad/s}
controls:
  tau_hub: {bounds: [-100, 100], unit: N m}
  tau_ls: {bounds: [-100, 100], unit: N m}
  tau_w: {bounds: [-30, 30], unit: N m}
  tau_rs: {bounds: [-60, 60], unit: N m}
  tau_re: {bounds: [-40, 40], unit: N m}
path_constraints:
  on_the_grip: "0.04 <= grip_s <= 0.16"
outputs:
  clubhead_speed: "speed(club.head)"
  club_angle: "angle(club)"
  club_rate: "angular_velocity(club)"
  grip_position: grip_s
  hand_speed: "speed(left_arm.wrist)"
time: {initial: 0}
objective: {sense: maximize}
phases:
  back:
    states:
      spine: {guess: [0.1, -1.4]}
      left_shoulder: {guess: ["3*pi/2 - 0.1", "3*pi/4 + 1.4"]}
      wrist: {guess: [0, "-pi/2"]}
      right_shoulder: {guess: [5.15, 4.89]}
      right_elbow: {guess: [-0.1, -2.08]}
      spine_dot: {initial: 0, final: 0, guess: [0, 0]}
      left_shoulder_dot: {initial: 0, final: 0, guess: [0, 0]}
      wrist_dot: {initial: 0, final: 0, guess: [0, 0]}
      right_shoulder_dot: {initial: 0, final: 0, guess: [0, 0]}
      right_elbow_dot: {guess: [0, 0]}
    initial_constraints:           # address: left arm and club in line down the plane
      arm_down: "angle(left_arm) == 3*pi/2"
      club_down: "angle(club) == 3*pi/2"
    final_constraints:
      club_back: "angle(club) <= pi/2"               # the shaft past vertical
    time: {final: free, bounds: [0.2, 1.0], guess: 0.6}   # t1, the top of the backswing
  down:
    states:
      spine: {guess: [-1.4, 0.3]}
      left_shoulder: {guess: ["3*pi/4 + 1.4", "3*pi/2 - 0.3"]}
      wrist: {guess: ["-pi/2", 0]}
      right_shoulder: {guess: [4.89, 5.06]}
      right_elbow: {guess: [-2.08, -0.1]}
      spine_dot: {guess: [0, 8]}
      left_shoulder_dot: {guess: [0, 8]}
      wrist_dot: {guess: [0, 15]}
      right_shoulder_dot: {guess: [0, 8]}
      right_elbow_dot: {guess: [0, 4]}
    final_constraints:
      club_vertical: "angle(club) == 3*pi/2"
      arm_vertical: "angle(left_arm) == 3*pi/2"
    objective: {terminal: "speed(club.head)"}
    time: {final: 1.2}    # tf, impact
