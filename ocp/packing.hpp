#pragma once
// Flat double layouts of what crosses the run's shared-memory segment: a subsystem's
// OcpParameters and the tick's Reference (without the contact schedule, which the segment carries
// as bytes) in, its BaseRowPrices out. Pack and unpack allocate nothing: the unpacked objects are sized once
// (makeParameters, referenceLike) and only their values are written. Values are copied bitwise, so
// a solve in another process sees exactly the inputs of an in-process solve.

#include <cstdint>

#include <Eigen/Core>

#include "ocp/problem.hpp"
#include "ocp/reference.hpp"

namespace splitmpc::ocp {

/// Doubles of packParameters: other_q, other_v (n_other x (N+1) each), other_a (n_other x N),
/// other_forces (3 n_other_contacts x N), twist_target (6 x (N+1)), twist_weight (N+1),
/// state_target (nx x (N+1)), state_weight (N+1), base_force_scale (N), base_force_reference
/// (3 nc x N), linear_cost (n), share_offset and share_target (ns x N each), share_tracking_weight;
/// column-major matrices one after the other.
std::int64_t packedParameterSize(const OcpProblem& problem);
/// Writes `parameters` (sizes as makeParameters(problem), checked) to out[0 .. packedParameterSize).
void packParameters(const OcpProblem& problem, const OcpParameters& parameters, double* out);
/// Reads what packParameters wrote into `parameters`, which must have makeParameters' sizes.
void unpackParameters(const OcpProblem& problem, const double* in, OcpParameters& parameters);

/// Doubles of packPrices: 0 unless problem.settings.base_row_prices (the solver computes none), else
/// q, v (nj x (N+1) each), a (nj x N), forces (3 nc x N), base_q (7 x (N+1)), base_v (6 x (N+1)),
/// base_a (6 x N), column-major one after the other (sizes as makeBaseRowPrices).
std::int64_t packedPriceSize(const OcpProblem& problem);
/// Writes `prices` (sizes as makeBaseRowPrices(problem), checked) to out[0 .. packedPriceSize).
void packPrices(const OcpProblem& problem, const BaseRowPrices& prices, double* out);
/// Reads what packPrices wrote into `prices`, which must have makeBaseRowPrices' sizes.
void unpackPrices(const OcpProblem& problem, const double* in, BaseRowPrices& prices);

/// Doubles of packReference for `model` and horizon N: base position 3, orientation 4, twist 6,
/// posture nj, foot positions 3 per contact, end-effector positions 3 per end-effector (each per
/// node, N + 1 columns), then one 0/1 per end-effector (active). The stance schedule is not in it.
std::int64_t packedReferenceSize(const model::Model& model, int N);
/// A reference with every member sized for `model` and N (values zero, all stance, unit quaternion).
Reference referenceLike(const model::Model& model, int N);
/// Writes `reference` (sizes as referenceLike(model, N), checked: std::invalid_argument) to
/// out[0 .. packedReferenceSize(model, N)).
void packReference(const model::Model& model, int N, const Reference& reference, double* out);
/// Reads what packReference(model, N, ...) wrote into `reference` (sized as referenceLike(model, N),
/// checked); the stance schedule is left untouched.
void unpackReference(const model::Model& model, int N, const double* in, Reference& reference);

}  // namespace splitmpc::ocp
