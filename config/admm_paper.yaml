# The paper's Algorithm 1 (Amatucci et al. 2024, sec. III-B): plain consensus ADMM on the base twist
# with one rho at every node, the proximal term at every node, the dual step 1, the others'
# last iterates handed on as they are, the base dynamics rows replicated in every local problem
# with contacts (a subsystem without, the arm, leaves its copy of the base free) and the base
# weights divided among them, one Ipopt iteration (one Newton step) per local solve. Every key is documented in admm/settings.hpp; config/admm.yaml holds the closed-loop
# settings that ship. The tests of the algorithm load this file (test/admm/admm_test_util.hpp).
rho: 50.0
rho_tail_scale: 1.0
sigma: 1.0
sigma_terminal_scale: 1.0
epsilon: 1.0e-3
max_iterations: 20
ipopt_iterations: 1
coupling_relaxation: 1.0
accept_infeasibility: 0.5
split_base_cost: true
free_contactless_base: true
coupling_prices: false
share_base_correction: false
wrench_sharing: false
share_weight: 1000.0
dual_step: 1.0
