// Monte Carlo ensembles of a case: the sampling maths moved to
// kernel/sampling.hpp, the [monte_carlo] / [dispersions] description to
// model/dispersion_spec.hpp and the sample source (CaseSampleSource) to
// model/sample_source.hpp; this header keeps the old include working.
#pragma once

#include "kernel/sampling.hpp"
#include "model/dispersion_spec.hpp"
#include "model/sample_source.hpp"
