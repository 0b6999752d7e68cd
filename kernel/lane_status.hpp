// Per-lane status codes. Kernels set them under masks and never throw; the
// driver reports them after the step. Stored as exact small integers in a
// lane of the state's own type so that masks stay in one domain.
#pragma once

namespace dtraj {

enum class LaneStatus : int {
  kRunning = 0,
  kTimeLimit = 1,     // reached the end time
  kGround = 2,        // crossed the ground plane: an impact
  kExitedDomain = 3,  // left the bounding box
  kOutOfTable = 4,    // left the aero table's range under the 'stop' policy
  kNonFinite = 5,     // the state became NaN or infinite
  kMaxSteps = 6,      // reached the step-count limit
  kImpact = 7,        // reached an absorbing facility surface
  kTarget = 8,        // reached a target surface that ends the flight
  kAtRest = 9,        // came to rest on a facility surface
  kOutOfRange = 10,   // a step left the range the facility scene can represent (its local frame's float range)
  kMaxContacts = 11,  // reached the per-sample facility contact limit
};

inline constexpr int kNumLaneStatus = 12;

inline const char* LaneStatusName(LaneStatus s) {
  switch (s) {
    case LaneStatus::kRunning: return "running";
    case LaneStatus::kTimeLimit: return "time_limit";
    case LaneStatus::kGround: return "ground";
    case LaneStatus::kExitedDomain: return "exited_domain";
    case LaneStatus::kOutOfTable: return "out_of_table";
    case LaneStatus::kNonFinite: return "non_finite";
    case LaneStatus::kMaxSteps: return "max_steps";
    case LaneStatus::kImpact: return "impact";
    case LaneStatus::kTarget: return "target";
    case LaneStatus::kAtRest: return "at_rest";
    case LaneStatus::kOutOfRange: return "out_of_range";
    case LaneStatus::kMaxContacts: return "max_contacts";
  }
  return "unknown";
}

}  // namespace dtraj
