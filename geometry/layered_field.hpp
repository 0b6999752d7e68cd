// Flow fields stacked in order of precedence: a point is served by the first
// layer that covers it (a plume grid that rises with the vehicle over the
// pad's fixed grid: [field] motion_blocks). Each layer keeps its own search
// hint (the hint's block carries the layer's number), so the layers' walks
// never start from each other's cells.
#pragma once

#include <memory>
#include <vector>

#include "kernel/flow_field.hpp"

namespace dtraj {

class LayeredField final : public FlowField {
 public:
  // layers[0] first. Throws std::invalid_argument for none or a null layer.
  explicit LayeredField(std::vector<std::shared_ptr<const FlowField>> layers);

  bool Sample(const Vec3d& p_W, double t_s, FieldHint* hint, GasSample* out) const override;
  void SampleLanes(int n, const double* x_W, const double* y_W, const double* z_W, const double* t_s,
                   FieldHint* hints, const GasLanes& out) const override;

  const std::vector<std::shared_ptr<const FlowField>>& layers() const { return layers_; }

 private:
  std::vector<std::shared_ptr<const FlowField>> layers_;
};

}  // namespace dtraj
