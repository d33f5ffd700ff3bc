# From double stance to single stance (issue 13): problems/double_stance.yaml's torso on two
# two-link legs (Winter 2009 segments, 1.80 m, 80 kg), standing at rest with both ankles pinned
# 0.3 m apart, releases the rear foot at a free time t1 and moves the torso over the front
# foot: at tf = 1 s the torso's centre of mass is above the front ankle (torso_x = xf), the
# torso upright, the rear foot 0.1 m off the ground and the body at rest (velocities zero). Least effort: the integral of the squared joint torques over both
# phases (the rear ankle's motor acts only while that ankle is on the ground).
# Phase `double`: both ankles are loop closures (cut: true) to ground, as in double_stance;
# their multipliers lam_rear_ankle_x/_y, lam_front_ankle_x/_y are the ground reactions on the
# shanks. Phase `single`: the rear ankle joint (with its motor and its torque control) is
# removed with null. The coordinates do not change: the torso is the floating root and the
# legs hang from the hips (relative angles), so both phases have the same 14 states, all
# continuous at t1 (continuity: all, the default). n = 7 in both; c = 4, then 2.
# The contact is bilateral in phase 1 (the pin may pull); after the release the rear foot stays
# above the floor (a path constraint of phase 2).
# No published optimum; the regression value is recorded from this project.
name: stance_to_single
source: "Winter (2009), Biomechanics and Motor Control of Human Movement, Table 4.1 (segments); task: this project"
parameters:
  H: 1.80
  BM: 80.0
  g: 9.81
  Lt: "0.245*H"
  mt: "0.100*BM"
  Ls: "0.246*H"
  ms: "0.0465*BM"
  Lhat: "0.288*H"
  mhat: "0.678*BM"
  xf: 0.15
  y_stand: 0.85
  clearance: 0.1
mechanics:
  coordinates: relative
  gravity: [0, "-g"]
  bodies:
    ground: {markers: {rear_foot: ["-xf", 0], front_foot: [xf, 0]}}
    torso: {mass: mhat, com: ["0.626*Lhat", 0], inertia: "mhat*(0.496*Lhat)^2"}
    rear_thigh: {mass: mt, com: ["0.433*Lt", 0], inertia: "mt*(0.323*Lt)^2", markers: {knee: [Lt, 0]}}
    rear_shank: {mass: ms, com: ["0.433*Ls", 0], inertia: "ms*(0.302*Ls)^2", markers: {ankle: [Ls, 0]}}
    front_thigh: {mass: mt, com: ["0.433*Lt", 0], inertia: "mt*(0.323*Lt)^2", markers: {knee: [Lt, 0]}}
    front_shank: {mass: ms, com: ["0.433*Ls", 0], inertia: "ms*(0.302*Ls)^2", markers: {ankle: [Ls, 0]}}
  joints:
    rear_hip: {type: revolute, parent: torso, child: rear_thigh}
    rear_knee: {type: revolute, parent: rear_thigh, child: rear_shank, parent_point: knee}
    rear_ankle: {type: revolute, parent: ground, child: rear_shank, parent_point: rear_foot,
                 child_point: ankle, cut: true}
    front_hip: {type: revolute, parent: torso, child: front_thigh}
    front_knee: {type: revolute, parent: front_thigh, child: front_shank, parent_point: knee}
    front_ankle: {type: revolute, parent: ground, child: front_shank, parent_point: front_foot,
                  child_point: ankle, cut: true}
  actuators:
    rear_hip: tau_rh
    rear_knee: tau_rk
    rear_ankle: tau_ra
    front_hip: tau_fh
    front_knee: tau_fk
    front_ankle: tau_fa
states:
  torso_x: {unit: m}
  torso_y: {unit: m}
  torso_theta: {unit: rad}
  rear_hip: {unit: rad}
  rear_knee: {bounds: [-2.5, -0.05], unit: rad}
  front_hip: {unit: rad}
  front_knee: {bounds: [-2.5, -0.05], unit: rad}
  torso_x_dot: {unit: m/s}
  torso_y_dot: {unit: m/s}
  torso_theta_dot: {unit: rad/s}
  rear_hip_dot: {unit: rad/s}
  rear_knee_dot: {unit: rad/s}
  front_hip_dot: {unit: rad/s}
  front_knee_dot: {unit: rad/s}
controls:
  tau_rh: {bounds: [-400, 400], unit: N m}
  tau_rk: {bounds: [-400, 400], unit: N m}
  tau_ra: {bounds: [-300, 300], unit: N m}
  tau_fh: {bounds: [-400, 400], unit: N m}
  tau_fk: {bounds: [-400, 400], unit: N m}
  tau_fa: {bounds: [-300, 300], unit: N m}
outputs:
  rear_foot_height: "pos_y(rear_shank.ankle)"
time: {initial: 0}
# each phase inherits this running cost; the single-stance phase drops tau_ra
objective: {running: "tau_rh^2 + tau_rk^2 + tau_ra^2 + tau_fh^2 + tau_fk^2 + tau_fa^2"}
phases:
  double:
    states:
      torso_x: {initial: 0, guess: [0, 0.08]}
      torso_y: {initial: "y_stand + 0.626*Lhat", guess: "y_stand + 0.626*Lhat"}
      torso_theta: {initial: "pi/2", guess: "pi/2"}
      rear_hip: {guess: -3.099}
      rear_knee: {guess: -0.433}
      front_hip: {guess: -2.75}
      front_knee: {guess: -0.433}
      torso_x_dot: {initial: 0}
      torso_y_dot: {initial: 0}
      torso_theta_dot: {initial: 0}
      rear_hip_dot: {initial: 0}
      rear_knee_dot: {initial: 0}
      front_hip_dot: {initial: 0}
      front_knee_dot: {initial: 0}
    time: {final: free, bounds: [0.1, 0.9], guess: 0.5}       # t1: the rear foot's release
  single:
    mechanics:
      joints: {rear_ankle: null}          # the rear foot leaves the ground
      actuators: {rear_ankle: null}       # and its ankle motor with it
    controls: {tau_ra: null}
    objective: {running: "tau_rh^2 + tau_rk^2 + tau_fh^2 + tau_fk^2 + tau_fa^2"}
    states:
      torso_x: {final: xf, guess: [0.08, 0.15]}
      torso_y: {guess: "y_stand + 0.626*Lhat"}
      torso_theta: {final: "pi/2", guess: "pi/2"}
      rear_hip: {guess: [-3.099, -2.9]}
      rear_knee: {guess: [-0.433, -1.2]}
      front_hip: {guess: -2.9}
      front_knee: {guess: -0.433}
      torso_x_dot: {final: 0}
      torso_y_dot: {final: 0}
      torso_theta_dot: {final: 0}
      rear_hip_dot: {final: 0}
      rear_knee_dot: {final: 0}
      front_hip_dot: {final: 0}
      front_knee_dot: {final: 0}
    path_constraints:
      above_floor: "pos_y(rear_shank.ankle) >= 0"
    final_constraints:
      foot_lifted: "pos_y(rear_shank.ankle) >= clearance"
    time: {final: 1.0}
