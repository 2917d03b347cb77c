#include "ocp/settings.hpp"

#include <cmath>
#include <fstream>
#include <set>

#include <yaml-cpp/yaml.h>

#include "model/config_error.hpp"

namespace splitmpc::ocp {

namespace {

/// Reads keys of one file with messages "<file>: <key> (line N): <problem>".
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& key, const std::string& problem) const {
    std::string where = key;
    if (node.IsDefined() && node.Mark().line >= 0) where += " (line " + std::to_string(node.Mark().line + 1) + ")";
    throw configError(file_, where, problem);
  }

  /// Refuses keys of `map` not in `known`.
  void onlyKeys(const YAML::Node& map, const std::string& key, const std::set<std::string>& known) const {
    if (!map.IsMap()) fail(map, key, "is not a mapping (expected keys " + list(known) + ")");
    for (const auto& kv : map) {
      if (!kv.first.IsScalar())  // e.g. `[]: 1`; as<std::string>() would throw YAML::BadConversion
        fail(kv.first, key.empty() ? "key" : key + ".<key>", "is not a name (expected one of: " + list(known) + ")");
      const std::string k = kv.first.Scalar();
      if (!known.count(k))
        fail(kv.first, key.empty() ? k : key + "." + k, "unknown key (expected one of: " + list(known) + ")");
    }
  }

  double number(const YAML::Node& node, const std::string& key, const std::string& unit) const {
    if (!node.IsScalar()) fail(node, key, "is not a scalar (expected a number in " + unit + ")");
    double v = 0.0;
    try {
      v = node.as<double>();
    } catch (const YAML::Exception&) {
      fail(node, key, "'" + node.Scalar() + "' is not a number (expected a number in " + unit + ")");
    }
    if (!std::isfinite(v)) fail(node, key, "'" + node.Scalar() + "' is not finite (expected a finite number in " + unit + ")");
    return v;
  }

  int integer(const YAML::Node& node, const std::string& key) const {
    const double v = number(node, key, "a count");
    if (v != std::floor(v) || std::fabs(v) > 1e9) fail(node, key, formatNumber(v) + " is not an integer (expected an integer)");
    return static_cast<int>(v);
  }

  Eigen::Vector3d vector3(const YAML::Node& node, const std::string& key, const std::string& unit) const {
    if (!node.IsSequence() || node.size() != 3)
      fail(node, key, "is not a list of 3 numbers (expected [x, y, z] in " + unit + ")");
    Eigen::Vector3d v;
    for (std::size_t i = 0; i < 3; ++i) v[static_cast<int>(i)] = number(node[i], key + "[" + std::to_string(i) + "]", unit);
    return v;
  }

  std::string string(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(node, key, "is not a scalar (expected a name)");
    return node.Scalar();
  }

  const std::string& file() const { return file_; }

 private:
  static std::string list(const std::set<std::string>& s) {
    return joinNames(std::vector<std::string>(s.begin(), s.end()));
  }
  std::string file_;
};

void check(bool ok, const std::string& source, const std::string& key, const std::string& problem) {
  if (!ok) throw configError(source, key, problem);
}

std::string num(double v) { return formatNumber(v); }

void checkWeights3(const Eigen::Vector3d& w, const std::string& source, const std::string& key) {
  for (int i = 0; i < 3; ++i)
    check(std::isfinite(w[i]) && w[i] >= 0.0, source, key + "[" + std::to_string(i) + "]",
          num(w[i]) + " (expected a finite weight >= 0)");
}

}  // namespace

std::string defaultOcpSettingsPath() { return std::string(SPLITMPC_OCP_CONFIG_DIR) + "/ocp.yaml"; }

void validateOcpSettings(const OcpSettings& s) {
  const std::string& f = s.source;
  check(s.nodes >= 2 && s.nodes <= 1000, f, "horizon.nodes", std::to_string(s.nodes) + " (expected an integer in [2, 1000])");
  check(std::isfinite(s.dt) && s.dt > 0.0 && s.dt <= 0.1, f, "horizon.dt", num(s.dt) + " (expected a time step in (0, 0.1] s)");
  check(std::isfinite(s.friction_coefficient) && s.friction_coefficient > 0.0 && s.friction_coefficient <= 2.0, f,
        "contact.friction_coefficient", num(s.friction_coefficient) + " (expected mu in (0, 2])");
  check(std::isfinite(s.max_normal_force) && s.max_normal_force > 0.0, f, "contact.max_normal_force",
        num(s.max_normal_force) + " (expected a force > 0 N)");
  check(std::isfinite(s.baumgarte_gain) && s.baumgarte_gain >= 0.0 && s.baumgarte_gain * s.dt < 1.0, f,
        "contact.baumgarte_gain", num(s.baumgarte_gain) + " (expected a gain >= 0 1/s with gain * dt < 1)");
  const CostWeights& w = s.weights;
  checkWeights3(w.base_position, f, "weights.base_position");
  checkWeights3(w.base_orientation, f, "weights.base_orientation");
  checkWeights3(w.base_linear_velocity, f, "weights.base_linear_velocity");
  checkWeights3(w.base_angular_velocity, f, "weights.base_angular_velocity");
  checkWeights3(w.contact_force, f, "weights.contact_force");
  checkWeights3(w.swing_foot, f, "weights.swing_foot");
  checkWeights3(w.end_effector, f, "weights.end_effector");
  const std::pair<const char*, double> scalars[] = {{"weights.joint_position", w.joint_position},
                                                    {"weights.joint_velocity", w.joint_velocity},
                                                    {"weights.joint_torque", w.joint_torque},
                                                    {"weights.terminal_scale", w.terminal_scale}};
  for (const auto& [key, value] : scalars)
    check(std::isfinite(value) && value >= 0.0, f, key, num(value) + " (expected a finite weight >= 0)");
  for (const auto& [joint, value] : w.joint_position_overrides)
    check(std::isfinite(value) && value >= 0.0, f, "weights.joint_position_overrides." + joint,
          num(value) + " (expected a finite weight >= 0)");
  check(s.max_iter >= 1, f, "solver.max_iter", std::to_string(s.max_iter) + " (expected an iteration cap >= 1)");
  check(s.cold_max_iter >= 1, f, "solver.cold_max_iter", std::to_string(s.cold_max_iter) + " (expected an iteration cap >= 1)");
  const std::pair<const char*, double> positives[] = {{"solver.tol", s.tol},
                                                      {"solver.constr_viol_tol", s.constr_viol_tol},
                                                      {"solver.acceptable_tol", s.acceptable_tol},
                                                      {"solver.warm_mu_init", s.warm_mu_init},
                                                      {"solver.warm_bound_push", s.warm_bound_push},
                                                      {"solver.warm_mult_bound_push", s.warm_mult_bound_push},
                                                      {"solver.accept_infeasibility", s.accept_infeasibility}};
  for (const auto& [key, value] : positives)
    check(std::isfinite(value) && value > 0.0 && value < 1.0, f, key, num(value) + " (expected a number in (0, 1))");
  check(s.mumps_permuting_scaling >= 0 && s.mumps_permuting_scaling <= 7, f, "solver.mumps_permuting_scaling",
        std::to_string(s.mumps_permuting_scaling) + " (expected an integer in [0, 7])");
  check(s.print_level >= 0 && s.print_level <= 12, f, "solver.print_level",
        std::to_string(s.print_level) + " (expected an Ipopt print level in [0, 12])");
  check(s.linear_solver != LinearSolver::Riccati || s.hessian == HessianMode::GaussNewton, f, "solver.linear_solver",
        "'riccati' with solver.hessian other than gauss_newton (expected linear_solver: mumps for that Hessian)");
}

OcpSettings forRobot(OcpSettings settings, const model::RobotDescription& robot) {
  if (robot.joint_velocity_weight) {
    settings.weights.joint_velocity = *robot.joint_velocity_weight;
    settings.source += " (weights.joint_velocity from " + robot.yaml_path + ": tuning.joint_velocity_weight)";
  }
  return settings;
}

OcpSettings loadOcpSettings(const std::string& path) {
  {
    std::ifstream probe(path);
    if (!probe) throw configError(path, "<file>", "cannot be opened (expected an OCP settings YAML file)");
  }
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::ParserException& e) {
    throw configError(path, "line " + std::to_string(e.mark.line + 1), std::string("is not valid YAML: ") + e.msg);
  } catch (const YAML::Exception& e) {
    throw configError(path, "<file>", std::string("cannot be read: ") + e.what());
  }
  OcpSettings s;
  s.source = path;
  if (root.IsNull()) return s;
  const Reader r(path);
  r.onlyKeys(root, "", {"horizon", "contact", "weights", "solver"});
  if (const YAML::Node h = root["horizon"]) {
    r.onlyKeys(h, "horizon", {"nodes", "dt"});
    if (h["nodes"]) s.nodes = r.integer(h["nodes"], "horizon.nodes");
    if (h["dt"]) s.dt = r.number(h["dt"], "horizon.dt", "s");
  }
  if (const YAML::Node c = root["contact"]) {
    r.onlyKeys(c, "contact", {"friction_coefficient", "max_normal_force", "baumgarte_gain"});
    if (c["friction_coefficient"]) s.friction_coefficient = r.number(c["friction_coefficient"], "contact.friction_coefficient", "-");
    if (c["max_normal_force"]) s.max_normal_force = r.number(c["max_normal_force"], "contact.max_normal_force", "N");
    if (c["baumgarte_gain"]) s.baumgarte_gain = r.number(c["baumgarte_gain"], "contact.baumgarte_gain", "1/s");
  }
  if (const YAML::Node w = root["weights"]) {
    r.onlyKeys(w, "weights",
               {"base_position", "base_orientation", "base_linear_velocity", "base_angular_velocity", "joint_position",
                "joint_position_overrides", "joint_velocity", "joint_torque", "contact_force", "swing_foot",
                "end_effector", "terminal_scale"});
    CostWeights& cw = s.weights;
    const std::pair<const char*, Eigen::Vector3d*> vecs[] = {{"base_position", &cw.base_position},
                                                             {"base_orientation", &cw.base_orientation},
                                                             {"base_linear_velocity", &cw.base_linear_velocity},
                                                             {"base_angular_velocity", &cw.base_angular_velocity},
                                                             {"contact_force", &cw.contact_force},
                                                             {"swing_foot", &cw.swing_foot},
                                                             {"end_effector", &cw.end_effector}};
    for (const auto& [key, out] : vecs)
      if (w[key]) *out = r.vector3(w[key], std::string("weights.") + key, "weight units");
    const std::pair<const char*, double*> scalars[] = {{"joint_position", &cw.joint_position},
                                                       {"joint_velocity", &cw.joint_velocity},
                                                       {"joint_torque", &cw.joint_torque},
                                                       {"terminal_scale", &cw.terminal_scale}};
    for (const auto& [key, out] : scalars)
      if (w[key]) *out = r.number(w[key], std::string("weights.") + key, "weight units");
    if (const YAML::Node o = w["joint_position_overrides"]) {
      if (!o.IsMap()) r.fail(o, "weights.joint_position_overrides", "is not a mapping (expected {JOINT: weight})");
      for (const auto& kv : o) {
        const std::string joint = r.string(kv.first, "weights.joint_position_overrides.<key>");
        cw.joint_position_overrides[joint] = r.number(kv.second, "weights.joint_position_overrides." + joint, "1/rad^2");
      }
    }
  }
  if (const YAML::Node v = root["solver"]) {
    r.onlyKeys(v, "solver",
               {"hessian", "max_iter", "cold_max_iter", "tol", "constr_viol_tol", "acceptable_tol", "warm_mu_init",
                "warm_bound_push", "warm_mult_bound_push", "accept_infeasibility", "print_level",
                "mumps_permuting_scaling", "linear_solver"});
    if (v["linear_solver"]) {
      const std::string ls = r.string(v["linear_solver"], "solver.linear_solver");
      if (ls == "riccati") s.linear_solver = LinearSolver::Riccati;
      else if (ls == "mumps") s.linear_solver = LinearSolver::Mumps;
      else r.fail(v["linear_solver"], "solver.linear_solver", "'" + ls + "' (expected one of: riccati, mumps)");
    }
    if (v["hessian"]) {
      const std::string h = r.string(v["hessian"], "solver.hessian");
      if (h == "gauss_newton") s.hessian = HessianMode::GaussNewton;
      else if (h == "limited_memory") s.hessian = HessianMode::LimitedMemory;
      else if (h == "exact") s.hessian = HessianMode::Exact;
      else r.fail(v["hessian"], "solver.hessian", "'" + h + "' (expected one of: gauss_newton, limited_memory, exact)");
    }
    if (v["max_iter"]) s.max_iter = r.integer(v["max_iter"], "solver.max_iter");
    if (v["cold_max_iter"]) s.cold_max_iter = r.integer(v["cold_max_iter"], "solver.cold_max_iter");
    if (v["print_level"]) s.print_level = r.integer(v["print_level"], "solver.print_level");
    if (v["mumps_permuting_scaling"])
      s.mumps_permuting_scaling = r.integer(v["mumps_permuting_scaling"], "solver.mumps_permuting_scaling");
    const std::pair<const char*, double*> nums[] = {{"tol", &s.tol},
                                                    {"constr_viol_tol", &s.constr_viol_tol},
                                                    {"acceptable_tol", &s.acceptable_tol},
                                                    {"warm_mu_init", &s.warm_mu_init},
                                                    {"warm_bound_push", &s.warm_bound_push},
                                                    {"warm_mult_bound_push", &s.warm_mult_bound_push},
                                                    {"accept_infeasibility", &s.accept_infeasibility}};
    for (const auto& [key, out] : nums)
      if (v[key]) *out = r.number(v[key], std::string("solver.") + key, "-");
  }
  validateOcpSettings(s);
  return s;
}

}  // namespace splitmpc::ocp
