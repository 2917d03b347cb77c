#include "admm/settings.hpp"

#include <cmath>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "model/config_error.hpp"
#include "model/yaml_util.hpp"

namespace splitmpc::admm {

namespace {

using model::yaml::at;
using model::yaml::boolean;
using model::yaml::integer;
using model::yaml::number;

constexpr double kGoldenRatio = 1.6180339887498949;  // (1 + sqrt 5) / 2: the bound of the dual step

void check(bool ok, const std::string& source, const std::string& key, const std::string& problem) {
  if (!ok) throw configError(source, key, problem);
}

}  // namespace

void validateAdmmSettings(const AdmmSettings& s) {
  const std::string& f = s.source;
  check(s.rho > 0.0, f, "rho", formatNumber(s.rho) + " is not positive (expected rho > 0)");
  check(s.rho_tail_scale >= 1.0 && std::isfinite(s.rho_tail_scale), f, "rho_tail_scale",
        formatNumber(s.rho_tail_scale) + " is below 1 (expected the factor of rho at the last node, >= 1)");
  check(s.sigma >= 0.0 && std::isfinite(s.sigma), f, "sigma", formatNumber(s.sigma) + " is not a finite number >= 0 (expected sigma >= 0)");
  check(s.sigma_terminal_scale >= 0.0 && std::isfinite(s.sigma_terminal_scale), f, "sigma_terminal_scale",
        formatNumber(s.sigma_terminal_scale) + " is not a finite number >= 0 (expected the factor of sigma at the terminal node, >= 0)");
  check(s.epsilon > 0.0, f, "epsilon", formatNumber(s.epsilon) + " is not positive (expected epsilon > 0)");
  check(s.max_iterations >= 1, f, "max_iterations", std::to_string(s.max_iterations) + " is below 1 (expected an integer >= 1)");
  check(s.ipopt_iterations >= 1, f, "ipopt_iterations",
        std::to_string(s.ipopt_iterations) + " is below 1 (expected an integer >= 1)");
  check(s.dual_step > 0.0 && s.dual_step < kGoldenRatio, f, "dual_step",
        formatNumber(s.dual_step) + " is outside (0, 1.6180...) (expected theta in (0, (1 + sqrt 5) / 2))");
  check(s.accept_infeasibility > 0.0 && s.accept_infeasibility < 1.0, f, "accept_infeasibility",
        formatNumber(s.accept_infeasibility) + " is outside (0, 1) (expected a violation bound in (0, 1))");
  check(s.coupling_relaxation > 0.0 && s.coupling_relaxation <= 1.0, f, "coupling_relaxation",
        formatNumber(s.coupling_relaxation) + " is outside (0, 1] (expected beta in (0, 1])");
  check(s.share_weight > 0.0 && std::isfinite(s.share_weight), f, "share_weight",
        formatNumber(s.share_weight) + " is not a positive number (expected w > 0, 1 / row unit^2)");
  check(!(s.wrench_sharing && s.coupling_prices), f, "wrench_sharing",
        "true together with coupling_prices (expected one of the two: sharing makes the prices unnecessary)");
}

AdmmSettings forRobot(AdmmSettings settings, const model::RobotDescription& robot) {
  if (robot.ipopt_iterations) settings.ipopt_iterations = *robot.ipopt_iterations;
  if (robot.share_weight) settings.share_weight = *robot.share_weight;
  return settings;
}

AdmmSettings loadAdmmSettings(const std::string& path) {
  const YAML::Node root = model::yaml::loadSettingsFile(
      path, "an ADMM settings YAML",
      {"rho", "rho_tail_scale", "sigma", "sigma_terminal_scale", "epsilon", "max_iterations", "ipopt_iterations", "dual_step",
       "accept_infeasibility", "coupling_relaxation", "split_base_cost", "free_contactless_base", "coupling_prices",
       "share_base_correction", "wrench_sharing", "share_weight"});
  AdmmSettings s;
  s.source = path;
  if (root.IsNull()) return s;
  if (root["rho"]) s.rho = number(path, root["rho"], "rho");
  if (root["rho_tail_scale"]) s.rho_tail_scale = number(path, root["rho_tail_scale"], "rho_tail_scale");
  if (root["sigma"]) s.sigma = number(path, root["sigma"], "sigma");
  if (root["sigma_terminal_scale"]) s.sigma_terminal_scale = number(path, root["sigma_terminal_scale"], "sigma_terminal_scale");
  if (root["epsilon"]) s.epsilon = number(path, root["epsilon"], "epsilon");
  if (root["max_iterations"]) s.max_iterations = integer(path, root["max_iterations"], "max_iterations");
  if (root["ipopt_iterations"]) s.ipopt_iterations = integer(path, root["ipopt_iterations"], "ipopt_iterations");
  if (root["dual_step"]) s.dual_step = number(path, root["dual_step"], "dual_step");
  if (root["accept_infeasibility"]) s.accept_infeasibility = number(path, root["accept_infeasibility"], "accept_infeasibility");
  if (root["split_base_cost"]) s.split_base_cost = boolean(path, root["split_base_cost"], "split_base_cost");
  if (root["free_contactless_base"])
    s.free_contactless_base = boolean(path, root["free_contactless_base"], "free_contactless_base");
  if (root["coupling_prices"]) s.coupling_prices = boolean(path, root["coupling_prices"], "coupling_prices");
  if (root["share_base_correction"])
    s.share_base_correction = boolean(path, root["share_base_correction"], "share_base_correction");
  if (root["wrench_sharing"]) s.wrench_sharing = boolean(path, root["wrench_sharing"], "wrench_sharing");
  if (root["share_weight"]) s.share_weight = number(path, root["share_weight"], "share_weight");
  if (root["coupling_relaxation"]) s.coupling_relaxation = number(path, root["coupling_relaxation"], "coupling_relaxation");
  validateAdmmSettings(s);
  return s;
}

std::string defaultAdmmSettingsPath() { return std::string(SPLITMPC_ADMM_CONFIG_DIR) + "/admm.yaml"; }

ocp::OcpSettings subsystemSettings(const ocp::OcpSettings& settings, const std::vector<ocp::Subsystem>& partition,
                                   const AdmmSettings& admm) {
  const int num_subsystems = static_cast<int>(partition.size());
  if (num_subsystems < 1) throw std::invalid_argument("subsystemSettings: empty partition");
  // Free base rows for the contactless subsystems of a split, as long as one subsystem keeps them
  // (the centralized problem, or a robot without contacts, keeps its rows).
  int with_contacts = 0;
  for (const ocp::Subsystem& p : partition) with_contacts += p.nc() > 0 ? 1 : 0;
  const bool free_base = admm.free_contactless_base && num_subsystems > 1 && with_contacts > 0;
  const int with_rows = free_base ? with_contacts : num_subsystems;  // they carry the base cost
  ocp::OcpSettings s = settings;
  const double share = admm.split_base_cost ? 1.0 / with_rows : 1.0;
  s.weights.base_position *= share;
  s.weights.base_orientation *= share;
  s.weights.base_linear_velocity *= share;
  s.weights.base_angular_velocity *= share;
  s.accept_infeasibility = admm.accept_infeasibility;
  s.free_base_dynamics = free_base;
  // Wrench sharing needs two subsystems at least; one (the centralized problem) keeps its rows.
  const bool sharing = admm.wrench_sharing && num_subsystems > 1;
  s.base_row_prices = admm.coupling_prices || sharing;  // sharing uses the own base prices
  s.base_share = sharing;  // (subsystems with base rows only, see OcpProblem)
  return s;
}

}  // namespace splitmpc::admm
