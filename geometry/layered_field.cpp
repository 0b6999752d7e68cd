#include "geometry/layered_field.hpp"

#include <memory>
#include <stdexcept>

namespace dtraj {

namespace {

// The hint's block holds layer * kLayerStride + the layer's own block.
constexpr std::int64_t kLayerStride = std::int64_t{1} << 32;

// Layer L's own hint: the one it left, else a fresh one.
FieldHint Local(const FieldHint& h, std::size_t layer) {
  if (h.block < 0 || h.block / kLayerStride != static_cast<std::int64_t>(layer)) return FieldHint{};
  FieldHint local = h;
  local.block = h.block % kLayerStride;
  return local;
}

FieldHint Tagged(const FieldHint& local, std::size_t layer) {
  FieldHint h = local;
  if (local.block >= 0) h.block = static_cast<std::int64_t>(layer) * kLayerStride + local.block;
  return h;
}

}  // namespace

LayeredField::LayeredField(std::vector<std::shared_ptr<const FlowField>> layers) : layers_(std::move(layers)) {
  if (layers_.empty()) throw std::invalid_argument("a layered field needs at least one layer");
  for (const auto& l : layers_)
    if (!l) throw std::invalid_argument("a layered field's layer is missing");
}

bool LayeredField::Sample(const Vec3d& p_W, double t_s, FieldHint* hint, GasSample* out) const {
  for (std::size_t L = 0; L < layers_.size(); ++L) {
    FieldHint h = Local(*hint, L);
    if (!layers_[L]->Sample(p_W, t_s, &h, out)) continue;
    *hint = Tagged(h, L);
    return true;
  }
  return false;
}

void LayeredField::SampleLanes(int n, const double* x_W, const double* y_W, const double* z_W, const double* t_s,
                               FieldHint* hints, const GasLanes& out) const {
  // every lane starts outside; each layer serves the lanes no earlier layer
  // covered, compacted into a batch of their own
  thread_local std::vector<double> x, y, z, t, values;
  thread_local std::vector<FieldHint> h;
  thread_local std::vector<int> lane;
  thread_local std::unique_ptr<bool[]> inside;
  thread_local std::size_t inside_size = 0;
  lane.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) lane[static_cast<std::size_t>(i)] = i, out.Set(i, false, GasSample{});
  int left = n;
  for (std::size_t L = 0; L < layers_.size() && left > 0; ++L) {
    x.resize(static_cast<std::size_t>(left)), y.resize(x.size()), z.resize(x.size()), t.resize(x.size());
    h.resize(x.size());
    if (inside_size < x.size()) inside.reset(new bool[x.size()]), inside_size = x.size();
    values.resize(static_cast<std::size_t>(GasLanes::kQuantities) * x.size());
    for (int k = 0; k < left; ++k) {
      const int i = lane[static_cast<std::size_t>(k)];
      x[k] = x_W[i], y[k] = y_W[i], z[k] = z_W[i], t[k] = t_s[i], h[k] = Local(hints[i], L);
    }
    const GasLanes part{values.data(), left, inside.get()};
    layers_[L]->SampleLanes(left, x.data(), y.data(), z.data(), t.data(), h.data(), part);
    int still = 0;
    for (int k = 0; k < left; ++k) {
      const int i = lane[static_cast<std::size_t>(k)];
      if (part.inside[k]) {
        out.Set(i, true, part.Get(k));
        hints[i] = Tagged(h[k], L);
      } else {
        lane[static_cast<std::size_t>(still++)] = i;
      }
    }
    left = still;
  }
}

}  // namespace dtraj
