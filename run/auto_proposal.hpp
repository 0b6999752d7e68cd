// An automatic proposal for importance sampling ([monte_carlo]
// auto_proposal): the cross-entropy method (Rubinstein 1999; de Boer et al.
// 2005). Pilot runs, each of its own samples (seeds apart from the
// ensemble's), fly the case with the current proposals; the samples with the
// event, weighted by their likelihood ratios, give each dispersed quantity's
// new proposal: the family nearest (in Kullback-Leibler divergence) to the
// nominal distribution given the event, which for these families is the
// weighted mean and spread of the quantity among them:
//   normal nominal                    -> normal (mean, sd)
//   uniform or truncated normal       -> truncated normal on the nominal's bounds
//   lognormal                         -> lognormal (mean and sd of ln x)
//   discrete, and the debris class    -> the weighted shares (kept >= 1 % / K)
// each smoothed against the proposal before it (new = s x update + (1 - s)
// x old) and with a spread of at least 5 % of the nominal's, so that no
// value the nominal can draw is lost. The ensemble then flies with the last
// proposals as an importance-sampled run. Deterministic: the same case
// gives the same proposals in every process (shards, resume, MPI).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "io/case_reader.hpp"

namespace dtraj {

struct AdaptIteration {
  std::uint64_t samples = 0;  // flown in this pilot
  std::uint64_t events = 0;   // of which had the event
  double estimate = 0;        // the pilot's weighted estimate of the event's probability
  std::vector<std::string> proposals;  // after the update (DescribeProposals)
};

struct AdaptReport {
  std::string event, name;
  std::vector<AdaptIteration> iterations;
  double seconds = 0;
};

// Sets c's proposals by the cross-entropy method when the case asks for it
// (Case::auto_proposal; otherwise leaves it and returns an empty report).
// Throws std::runtime_error when a pilot finds fewer than min_events
// samples with the event (naming the counts and what to raise).
AdaptReport AdaptProposals(Case* c, int threads);

// "dispersions.velocity.y: normal(mean 4.2, sd 1.9)" for each quantity with a
// proposal (SI values), "dispersions.debris: weights 0.3, 0.7" for the class.
std::vector<std::string> DescribeProposals(const Case& c);

}  // namespace dtraj
