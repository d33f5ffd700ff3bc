# Four-bar closed chain (the chapter's worked example): a crank (th1, pivot at the origin),
# a coupler (th2, absolute angle) and a rocker (th3, pivot at (dx, dy)); the coupler tip must
# meet the rocker tip: two loop-closure constraints, n = 3, c = 2, dim Q_c = 1.
# Uniform rods (1 kg/m), gravity, a torque on the crank. Task: swing the crank from hanging
# (th1 = -pi/2) to upright (th1 = pi/2), rest to rest, in 1.5 s, minimising int tau^2 dt.
# Links 1, 2, 1.5 and ground 2 form a Grashof crank-rocker: the crank turns fully and the
# coupler-rocker pair never aligns, so Jc restricted to (th2, th3) stays invertible.
# The guesses of th2, th3 only pick the assembly branch (rocker tip above the ground line).
# No published optimum exists for a closed-chain task ; the
# regression value is recorded from this project and cross-checked between transcriptions.
name: four_bar
source: constrained-dynamics chapter, worked example "planar two-link closed chain"
parameters:
  l1: 1.0
  l2: 2.0
  l3: 1.5
  dx: 2.0
  dy: 0.0
  rho: 1.0
  m1: "rho*l1"
  m2: "rho*l2"
  m3: "rho*l3"
  g: 9.81
definitions:
  x1: "0.5*l1*cos(th1)"
  y1: "0.5*l1*sin(th1)"
  x2: "l1*cos(th1) + 0.5*l2*cos(th2)"
  y2: "l1*sin(th1) + 0.5*l2*sin(th2)"
  x3: "dx + 0.5*l3*cos(th3)"
  y3: "dy + 0.5*l3*sin(th3)"
mechanics:
  coordinates: [th1, th2, th3]
  kinetic_energy: >-
    0.5*m1*(dot(x1)^2 + dot(y1)^2) + 0.5*m1*l1^2/12*th1_dot^2
    + 0.5*m2*(dot(x2)^2 + dot(y2)^2) + 0.5*m2*l2^2/12*th2_dot^2
    + 0.5*m3*(dot(x3)^2 + dot(y3)^2) + 0.5*m3*l3^2/12*th3_dot^2
  potential_energy: "g*(m1*y1 + m2*y2 + m3*y3)"
  constraints:
    loop_x: "l1*cos(th1) + l2*cos(th2) - l3*cos(th3) - dx"
    loop_y: "l1*sin(th1) + l2*sin(th2) - l3*sin(th3) - dy"
  generalized_forces: {th1: tau}
states:
  th1: {initial: "-pi/2", final: "pi/2", unit: rad}
  th2: {guess: [1.18, 0.25], unit: rad}
  th3: {guess: [2.54, 1.61], unit: rad}
  th1_dot: {initial: 0, final: 0, unit: rad/s}
  th2_dot: {unit: rad/s}
  th3_dot: {unit: rad/s}
controls:
  tau: {bounds: [-100, 100], unit: N m}
time: {final: 1.5}
objective: {running: "tau^2"}
