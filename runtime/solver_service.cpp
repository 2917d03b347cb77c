#include "runtime/solver_service.hpp"

#include <sched.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <exception>
#include <stdexcept>

#include "ipc/link.hpp"
#include "model/config_error.hpp"
#include "ocp/packing.hpp"
#include "ocp/solver.hpp"

namespace splitmpc::runtime {

void pinToCore(int core) {
  const long online = ::sysconf(_SC_NPROCESSORS_ONLN);
  cpu_set_t set;
  CPU_ZERO(&set);
  if (core < 0 || core >= CPU_SETSIZE) throw std::runtime_error("core " + std::to_string(core) + " is not a core number");
  CPU_SET(core, &set);
  if (::sched_setaffinity(0, sizeof(set), &set) != 0)
    throw std::runtime_error("cannot pin to core " + std::to_string(core) + " (" + std::strerror(errno) + "; " +
                             std::to_string(online) + " cores online)");
}

int serve(const Run& run, const ServiceOptions& options) {
  std::vector<ocp::OcpProblem> problems = buildProblems(run);
  std::vector<const ocp::OcpProblem*> ptrs;
  int me = -1;
  for (std::size_t i = 0; i < problems.size(); ++i) {
    ptrs.push_back(&problems[i]);
    if (problems[i].subsystem.name == options.subsystem) me = static_cast<int>(i);
  }
  if (me < 0) {
    std::string names;
    for (const auto& p : problems) names += (names.empty() ? "" : ", ") + p.subsystem.name;
    throw ConfigError((partitionArgument(run.config).empty() ? std::string("centralized run") : partitionArgument(run.config)) +
                      ": subsystem '" + options.subsystem + "' is not in the partition (expected one of " + names + ")");
  }
  const ipc::LayoutSpec spec = layoutSpec(ptrs);
  const ocp::OcpProblem& problem = problems[static_cast<std::size_t>(me)];
  const model::Model& md = problem.model;
  const ocp::Layout& L = problem.layout;

  ipc::SolverLink link(options.run_id, spec, options.subsystem);
  ocp::SubsystemSolver solver(problem);
  ocp::OcpParameters parameters = ocp::makeParameters(problem);
  ocp::Reference reference = ocp::referenceLike(md, L.N);
  Eigen::VectorXd q0(md.nq), v0(md.nv);
  if (options.log)
    *options.log << "splitmpc_subsystem_solver: " << options.subsystem << " attached to " << link.segment().name()
                 << " (" << spec.describe() << "), pid " << ::getpid() << std::endl;

  long served = 0, failed = 0;
  for (;;) {
    const ipc::WaitStatus w = link.waitRequest(options.poll);
    if (w == ipc::WaitStatus::Exit) break;
    if (w == ipc::WaitStatus::Timeout) {
      if (options.stop && *options.stop) break;
      if (!link.coordinatorAlive()) {
        if (options.log)
          *options.log << "splitmpc_subsystem_solver: " << options.subsystem
                       << ": the coordinator is gone without an exit request; leaving" << std::endl;
        return kServiceCoordinatorGone;
      }
      continue;
    }
    const ipc::Request& r = link.request();
    ipc::Status& st = link.status();
    st.error[0] = '\0';
    st.iteration = r.iteration;
    st.tick = r.tick;
    try {
      if (r.command == ipc::Command::Shift) {
        solver.shift();
        st.ipopt_status = 0;
        st.iterations = 0;
        st.solve_time_s = st.eval_time_s = 0.0;
        st.accepted = 1;
        st.warm = 0;
      } else if (r.command == ipc::Command::Solve || r.command == ipc::Command::Cold) {
        const auto& c = link.consensus();
        q0 = c.initial_state.head(md.nq);
        v0 = c.initial_state.tail(md.nv);
        ocp::unpackReference(md, L.N, c.references.data(), reference);
        for (Eigen::Index k = 0; k < reference.stance.cols(); ++k)
          for (Eigen::Index j = 0; j < reference.stance.rows(); ++j) reference.stance(j, k) = c.contact_schedule(k, j) != 0;
        ocp::unpackParameters(problem, link.parameters.data(), parameters);
        if (r.command == ipc::Command::Cold) solver.reset();
        const ocp::StartMode mode = r.command == ipc::Command::Cold ? ocp::StartMode::Cold : ocp::StartMode::Warm;
        const ocp::SolveResult res = solver.solve(q0, v0, reference, parameters, mode, r.max_iterations);
        st.ipopt_status = static_cast<std::int32_t>(res.status);
        st.iterations = res.iterations;
        st.solve_time_s = res.solve_seconds;
        st.eval_time_s = res.eval_seconds;
        st.primal_infeasibility = res.primal_infeasibility;
        st.objective = res.objective;
        st.accepted = res.accepted ? 1 : 0;
        st.warm = res.warm ? 1 : 0;
        link.dual = solver.nlp().result().lambda;
        if (link.prices.size() > 0) ocp::packPrices(problem, solver.prices(), link.prices.data());
      } else {
        throw std::runtime_error("unknown command " + std::to_string(static_cast<unsigned>(r.command)));
      }
      const Eigen::VectorXd& x = solver.solution();
      link.primal = x;
      for (int k = 0; k <= L.N; ++k) link.twist.col(k) = x.segment<6>(L.v(k));
    } catch (const std::exception& e) {
      ++failed;
      ipc::setErrorText(st.error, e.what());
      st.accepted = 0;
      if (options.log) *options.log << "splitmpc_subsystem_solver: " << options.subsystem << ": " << e.what() << std::endl;
    }
    link.postResponse();
    ++served;
  }
  if (options.log) {
    *options.log << "splitmpc_subsystem_solver: " << options.subsystem << ": " << served << " requests served, " << failed
                 << " failed";
    if (const ocp::KktStatistics* k = solver.kktStatistics())
      *options.log << "; Riccati KKT solver: " << k->factorizations << " factorizations, " << k->solves << " solves, "
                   << k->refinements << " refinement steps, " << k->fallback_calls << " calls to MUMPS ("
                   << k->wrong_inertia << " reduced Hessians not positive definite, " << k->inaccurate
                   << " solves above the residual bound), " << 1e3 * k->factor_seconds << " ms factoring, "
                   << 1e3 * k->solve_seconds << " ms solving";
    *options.log << "; exiting" << std::endl;
  }
  return kServiceDone;
}

}  // namespace splitmpc::runtime
