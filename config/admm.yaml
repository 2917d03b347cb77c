# Consensus ADMM over the subsystems of a partition (admm/settings.hpp documents every key; all
# keys optional, unknown keys refused). These are the closed-loop settings with which the distributed
# MPC trots (docs/distributed.md, "The settings"); Algorithm 1 as in the paper (replicated base rows,
# split base weights, rho 50, one Ipopt iteration) is config/admm_paper.yaml.
rho: 10.0                 # weight of the consensus term 0.5 rho_k |v_base_i,k - (z_k - y_i,k)|^2 at node 0, s^2/m^2 (and s^2/rad^2)
rho_tail_scale: 30.0      # rho_k = rho (1 + (rho_tail_scale - 1) k / N), >= 1 (1: rho at every node, the paper): the newest nodes
                          # of the receding horizon have had the fewest ADMM iterations (docs/distributed.md, "rho,
                          # rho_tail_scale")
sigma: 1.0                # weight of the proximal term 0.5 sigma |x_i,k - x_i,k^prev|^2 (per state unit^-2)
sigma_terminal_scale: 0.0 # the proximal weight at the terminal node N is sigma * this, >= 0 (1: sigma at every node, the paper); 0: the
                          # newest node of the receding horizon is not held back (docs/distributed.md, "sigma, sigma_terminal_scale")
epsilon: 1.0e-3           # stop when ||r||_2 = sqrt(sum_i,k |v_base_i,k - z_k|^2) < epsilon (m/s, rad/s)
max_iterations: 20        # ADMM iteration cap of a run to convergence
ipopt_iterations: 3       # Ipopt iterations of each local solve per ADMM iteration, >= 1 (the paper: one Newton step); the
                          # closed-loop MPC runs one ADMM iteration per cycle, so this is a subsystem's budget per cycle (the
                          # centralized MPC's is ocp.yaml's solver.max_iter). A robot YAML's tuning.ipopt_iterations replaces
                          # it: the quadruped and the arm robot take 1, the real-time budget on 2 cores (docs/log.md)
coupling_relaxation: 0.5  # beta in (0, 1]: others' trajectories = beta new + (1 - beta) previous (1: the paper)
accept_infeasibility: 0.5 # a capped local solve is handed on below this constraint violation (row units), in (0, 1)
split_base_cost: false    # true: base weights divided by the count of subsystems with base rows (the local costs sum to the centralized one); false: full in each
free_contactless_base: true  # a subsystem without contacts (arm) leaves its base dynamics rows free (its base copy follows the consensus, no base cost)
coupling_prices: false    # true: each local cost prices its joints and forces by the others' base-row multipliers (fixed point = centralized
                          # optimum; needs converged local solves: with 1 Ipopt iteration at N = 50 the ADMM does not converge, see admm/settings.hpp)
share_base_correction: true # true: each of the S_b subsystems with base rows closes 1 / S_b of the base-wrench gap of the last iterate
                             # at the first intervals (its own forces count 1 + (S_b - 1)(1 - k / N) times their change in the base
                             # rows of interval k); exact at a fixed point; see admm/settings.hpp
wrench_sharing: true     # true: sharing ADMM on the base rows (each subsystem's rows = its share + the others'; one dual u): the
                          # fixed point is the centralized optimum with split_base_cost true and share_base_correction false
                          # (test/admm/test_centralized.cpp); with the shipped split_base_cost false every local cost carries the
                          # full base weights, so the shipped fixed point is the optimum of a problem whose base tracking counts
                          # once per subsystem with base rows (docs/distributed.md, "What a fixed point satisfies"); excludes coupling_prices
share_weight: 100.0       # w of 0.5 w |s_i - s_i^prev + mean_j s_j^prev + u|^2, 1 / (dt N)^2 (with wrench_sharing), > 0; 100 holds
                          # roll and yaw in the push trials (docs/distributed.md, "wrench_sharing, share_weight"; the trials: docs/log.md);
                          # a robot YAML's tuning.share_weight replaces it (anymal_c 0.5, anymal_kinova 20: docs/robots.md)
dual_step: 1.6            # theta in (0, 1.618): y_i += theta (v_i - z) (1: plain ADMM, the paper); the duals of the receding
                          # horizon keep up with the moving problem (docs/distributed.md, "dual_step")
