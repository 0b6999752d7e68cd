// CaseSampleSource: the samples of a built model (model/model.hpp) as the
// ensemble engine (kernel/ensemble.hpp) flies them; the draws follow
// model/dispersion_spec.hpp.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "kernel/ensemble.hpp"
#include "model/body.hpp"
#include "model/dispersion_spec.hpp"

namespace dtraj {

struct Case;

// One random draw of a sample: the quantity's stream id and the value drawn (SI).
struct StreamDraw {
  std::uint32_t stream = 0;
  double value = 0.0;
};

// The samples of a case. Without [monte_carlo], sample k is release k
// exactly (no draws); with it, sample k is release k % n_releases with the
// dispersions applied. Make() is const and thread-safe. The Case must
// outlive the source.
class CaseSampleSource : public SampleSource {
 public:
  explicit CaseSampleSource(const Case& c);

  std::size_t size() const override;
  BodyInit Make(std::size_t k) const override;

  // Names of the drawn parameters Draw() reports, in order (empty without
  // [monte_carlo]); they become columns of the ensemble summary:
  // in the case's units (dx_ft, dvx_ftps, mass_slug with units = "US"):
  //   dx_m dy_m dz_m             position offsets (the axes dispersed)
  //   dvx_mps dvy_mps dvz_mps    velocity offsets (the axes dispersed)
  //   psi0_deg theta0_deg phi0_deg  the initial attitude (any attitude dispersion): the
  //                              Euler angles given (nominal + offsets) or those of the
  //                              uniform draw, relative to the level frame
  //   rate0_degps p0_degps q0_degps r0_degps  the drawn |w_B| (signed) and the initial
  //                              body rates (any rate dispersion)
  //   mass_scale mass_kg, inertia_scale, cm_offset_scale  (each when dispersed)
  // The debris class drawn is reported through debris_index.
  std::vector<std::string> ParameterNames() const;

  // Sample k: its initial state and body, the values of ParameterNames(),
  // the release it starts from (index into Case::releases), its debris
  // class (index into Case::debris) and its weight: the likelihood ratio of
  // its draws, the product over every importance-sampled quantity of the
  // nominal density over the proposal's (exactly 1 without proposals). Any
  // output but `init` may be null.
  // With `draws`, also every random draw as drawn, by its stream id (kStream*;
  // a class: the index of the choice among DispersionSpec::debris_classes):
  // what the cross-entropy update of a proposal learns from.
  void Draw(std::size_t k, BodyInit* init, std::vector<double>* params, int* release_index, int* debris_index,
            double* weight = nullptr, std::vector<StreamDraw>* draws = nullptr) const;
  // Whether samples carry weights other than 1 (DispersionSpec::Weighted).
  bool weighted() const;

  // The id of sample k in outputs: the release id without [monte_carlo],
  // "sample_K" with it (it names the history file trajectories/<id>.csv).
  std::string SampleId(std::size_t k) const;

  bool monte_carlo() const;

 private:
  const Case& c_;
  std::vector<BodyParams<double>> class_params_;  // per debris class, from [debris]
  bool release_times_ = false;  // some release time is not 0 (or is dispersed): the t_release_s column
};

}  // namespace dtraj
