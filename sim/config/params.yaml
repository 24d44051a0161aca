# d6sim parameters: the paper's Table II (controller and timing), Table I
# (network conditions), the Delta6 model, the two arm profiles and the
# experiment set-ups (Sec. V). Override any entry with --set dotted.name=value;
# a 6-vector's components are addressed as .x .y .z .roll .pitch .yaw.

rates:
  f_physics_hz: 1000      # ODE world step and Delta6 encoder sampling
  f_c_hz: 250             # arm I/O rate, f_c^L = f_c^F (Table II)
  f_admt_hz: 150          # leader admittance loop (Table II)
  f_impd_hz: 150          # follower impedance loop (Table II)
  f_tele_hz: 50           # teleoperation messages (Table II)

delta6:
  k_s_nm_per_rad: 0.64    # Table II (SDK: 0.639236)
  variant: original       # original | double-springs-roll-pitch
  sensing: fixed          # fixed: the firmware's integer pipeline (common/d6fix), as the sensor reports |
                          # fixed-wire: also rounded through the CAN wire scales | double: counts -> theta -> common/delta6
  encoder_noise_counts: 0.0
  damping_lin_ns_per_m: 2.0       # small viscous damping of the mechanism
  damping_ang_nms_per_rad: 0.002
  tcp_mass_kg: 0.2                # moving platform + tool
  tcp_inertia_kgm2: 1.8e-4
  tip_radius_m: 0.01

leader:
  B: [60, 60, 100, 0.3, 0.3, 0.2]   # B^L, N*s/m and N*m*s/rad (Table II)
  notch:
    enabled: true
    f0_hz: 1.0            # Table II: 1 Hz / 1.2 / 0.27, all axes
    kappa: 1.2
    lambda: 0.27
  arm:                    # UFactory Lite6-like position servo (calibrated, see sim/README.md)
    profile: lite6
    delay_s: 0.0125          # calibrated (calibration section below)
    bandwidth_hz: 2.5        # calibrated
    damping_ratio: 1.0       # assumed: a critically damped position servo
    v_max_mps: 0.5
    a_max_mps2: 5.0
    w_max_radps: 3.14
    alpha_max_radps2: 20.0
    state_report: measured  # measured | commanded flange pose in the arm's state
    report_seq: true        # a commanded report names the command (client seq) it is

follower:
  K: [300, 300, 500, 2.4, 2.4, 1.2]   # K^F (Table II)
  B: [2, 2, 3, 0.2, 0.2, 0.1]         # B^F (Table II)
  tau_v_s: 0.03                        # velocity low-pass (Table II)
  damping_on: velocity                 # velocity (eq. 5: B*dX/dt, default) | velocity_error (B*de/dt)
  kp: [0.1, 0.1, 0.25, 20, 20, 40]     # k_p (Table II)
  ki: [0.01, 0.01, 0.02, 5, 5, 10]     # k_i (Table II)
  kd: [0, 0, 0, 0, 0, 0]               # k_d (not given in Table II)
  contact_wrench: [0.5, 0.5, 0.5, 0.02, 0.02, 0.02]  # integral only in contact (|W_i| >= this; 0 = always)
  arm:                    # Franka FR3-like position servo (not calibrated: set from specs)
    profile: fr3
    # The follower reports the flange pose it was last commanded (the WOS
    # interpolator's / libfranka's commanded pose); see sim/README.md.
    delay_s: 0.010
    bandwidth_hz: 15.0
    damping_ratio: 1.0
    v_max_mps: 1.7
    a_max_mps2: 13.0
    w_max_radps: 2.5
    alpha_max_radps2: 25.0
    state_report: commanded
    # The commanded report carries the client's sequence number of the command
    # it is, so the controller adds the increments sent since (host/control).
    report_seq: true

hand:                     # operator hand impedance (bilateral runs)
  k_npm: 300
  b_nspm: 15
  k_rot_nm_per_rad: 1.0
  b_rot_nms_per_rad: 0.05
  start_delay_s: 1.0      # d6sim world (leader): the hand starts this long after the first arm command

gripper:                  # d6sim world: the gripper channel's two ends (1-DOF models, sim/world/gripper.hpp)
  range_m: [0.0, 0.08]    # opening range of the leader's handle and the follower's gripper
  handle:                 # leader: the operator's handle, rendering the force reference
    mass_kg: 0.05
    finger_k_npm: 200     # the operator's fingers: spring-damper towards finger_target_m
    finger_b_nspm: 5
    finger_target_m: 0.04
    max_force_n: 20
  parallel:               # follower: position-servoed parallel gripper and the object it squeezes
    speed_mps: 0.1
    object_width_m: 0.03
    object_stiffness_npm: 2000
    default_force_limit_n: 20

server:                   # the teleop path's topology
  # legs: 1 = one emulated link per direction (default); 2 = leader-client ->
  # server -> follower-client (Sec. III-C) with the network profile on each leg,
  # the server relaying on arrival (sensitivity run, sim/README.md).
  legs: 1
  # reordering: true = each message arrives after its own delay (jitter can
  # reorder them; the receivers keep the newest by sequence number); false =
  # FIFO links (a message never overtakes an earlier one).
  reordering: true

teleop:
  watchdog_timeout_s: 0.25  # latest-sample hold: older than this -> follower holds its target, leader zeroes W^L_d

network:                  # Table I; applied to each leg of each direction of the teleop path
  local: {delay_mean_ms: 0,   delay_std_ms: 0,  loss_pct: 0.0}
  good:  {delay_mean_ms: 40,  delay_std_ms: 10, loss_pct: 0.0}
  fair:  {delay_mean_ms: 80,  delay_std_ms: 20, loss_pct: 0.5}
  poor:  {delay_mean_ms: 120, delay_std_ms: 40, loss_pct: 1.0}

plate:
  mu: 0.3
  stiffness_npm: 200000
  damping_nspm: 200

# Experiment set-ups (Sec. V). Each experiment reads its own section.
leader_bode:
  amplitude_n: 1.0
  freqs_hz: [0.3, 0.5, 0.7, 1.0, 1.25, 1.5, 1.75, 2.0, 2.5, 3.0, 4.0, 5.0]
  settle_s: 2.0
  cycles: 5
  min_measure_s: 2.0
follower_bode:
  amplitude_m: 0.010
  freqs_hz: [0.3, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0]
  settle_s: 2.0
  cycles: 5
  min_measure_s: 2.0
collision:
  plate_depth_m: 0.192
  target_depth_m: 0.200
  velocity: 0.05            # m/s; the paper uses 0.05 and 0.2
  hold_s: 3.0
bilateral:
  plate_depth_m: 0.030      # below X^F_0 along the tool z axis
  press_force_n: 3.0        # the operator aims at ~3 N normal contact
  drag_m: 0.05              # lateral drag along x
  approach_s: 2.0
  press_s: 1.5
  drag_s: 2.5
  lift_s: 1.5
  rest_s: 1.0
  repeats: 3

# The one calibration (sim/README.md): the Lite6 servo's transport delay and
# bandwidth (damping ratio fixed above) are fitted on the leader Bode plot with
# B_z = 60, notch off, local (Fig. 9: "a gain peak of ~10 dB near 1.5 Hz").
# Every other result is a prediction. `d6sim experiment calibrate-leader`.
calibration:
  B_z: 60
  target_peak_db: 10.0
  target_peak_hz: 1.5
  delay_s: [0.0, 0.01, 0.02, 0.03, 0.04, 0.05, 0.06]
  bandwidth_hz: [1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 5.0, 6.0, 8.0]
  freqs_hz: [0.7, 0.9, 1.1, 1.3, 1.5, 1.7, 2.0, 2.4, 2.8, 3.3]
