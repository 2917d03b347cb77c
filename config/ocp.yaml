# Whole-body OCP (ocp/settings.hpp documents every key; all keys optional).
horizon:
  nodes: 50                 # N shooting intervals
  dt: 0.01                  # s
contact:
  friction_coefficient: 0.6 # linear pyramid |f_x|, |f_y| <= mu f_z
  max_normal_force: 600.0   # N, upper bound on f_z of a stance foot
  baumgarte_gain: 20.0      # 1/s, stance foot z velocity = -K_b (p_z - r)
weights:                    # cost 0.5 sum_k r^T W r, W diagonal
  base_position: [100.0, 100.0, 500.0]         # 1/m^2, world x y z
  base_orientation: [500.0, 500.0, 200.0]      # on vec(conj(quat_ref) * quat)
  base_linear_velocity: [10.0, 10.0, 10.0]     # s^2/m^2, base frame
  base_angular_velocity: [10.0, 10.0, 10.0]    # s^2/rad^2, base frame
  joint_position: 10.0                         # 1/rad^2, every joint ...
  joint_position_overrides: {}                 # ... except these, {JOINT: weight}
  joint_velocity: 0.1                          # s^2/rad^2 (a robot YAML's tuning.joint_velocity_weight replaces it: anymal_kinova 1.0)
  joint_torque: 0.001                          # 1/(N m)^2
  contact_force: [0.001, 0.001, 0.001]         # 1/N^2, vs the stance feet's share of the weight
  swing_foot: [5000.0, 5000.0, 20000.0]        # 1/m^2, swing-foot position vs reference
  end_effector: [3000.0, 3000.0, 3000.0]       # 1/m^2, end-effector position vs target
  terminal_scale: 10.0                         # state weights at node N are multiplied by it
solver:
  hessian: gauss_newton     # gauss_newton | limited_memory | exact
                            #   gauss_newton: the cost's J^T W J (PSD), allocation-free
                            #   limited_memory: Ipopt's L-BFGS
                            #   exact: Hessian of the Lagrangian (cost + constraint curvature) by
                            #     automatic differentiation; its eval_h allocates and costs far more
                            #     than gauss_newton (not for the real-time loop)
  linear_solver: riccati    # riccati | mumps: what solves Ipopt's augmented system
                            #   riccati: the stage-wise Riccati recursion (kkt/), gauss_newton only
                            #   mumps: Ipopt's general sparse solver
  max_iter: 3               # Ipopt iterations per warm solve: the centralized MPC's budget per cycle (a subsystem's
                            #   in the ADMM is admm.yaml's ipopt_iterations)
  cold_max_iter: 200        # Ipopt iterations of a cold solve
  tol: 1.0e-6
  constr_viol_tol: 1.0e-8
  acceptable_tol: 1.0e-4
  warm_mu_init: 1.0e-6      # mu_init of a warm-started solve
  warm_bound_push: 1.0e-6   # bound_push/bound_frac (and warm_start_*) of a warm-started solve
  warm_mult_bound_push: 1.0e-6
  accept_infeasibility: 1.0e-2   # a capped solve is handed on only below this violation
  print_level: 0
  mumps_permuting_scaling: 0     # MUMPS analysis without MC64 permutation/scaling (why: ocp/settings.hpp)
