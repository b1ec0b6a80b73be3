// Advice on valid specs (issue 18): what the default mission will probably get wrong for this
// object, with the fields to change. Warnings, not errors: the spec runs as it is.
#ifndef UAVRECON_SIM_SPEC_ADVICE_H_
#define UAVRECON_SIM_SPEC_ADVICE_H_

#include <vector>

#include "sim/spec/validate.h"
#include "uavrecon/v1/mission.pb.h"

namespace uavrecon::spec {

// The warnings for a spec that FindSpecProblems accepts (on one it refuses, whatever can be
// judged). A mesh is measured with options.inspect_mesh when set; without it a mesh gets no
// advice. Each warning names the fields to change:
// - the object's top is above what the highest point of the first flight sees well
//   (planner.initial_height_m + planner.helix_height_m), or, for the thesis's fixed helix
//   and the helix baselines, the helix ends so high that the object is out of the view;
// - the polar cylinder leaves less than half the thesis's 3 m standoff between the vehicle and
//   the object, or more than the close stereo depth (SLAM's translation needs close points).
// Thread-safe.
std::vector<SpecProblem> FindSpecWarnings(const uavrecon::v1::MissionSpec& spec,
                                          const ValidationOptions& options = {});

}  // namespace uavrecon::spec

#endif  // UAVRECON_SIM_SPEC_ADVICE_H_
